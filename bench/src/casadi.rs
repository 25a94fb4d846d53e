//! CasADi's generated C, called through its documented calling convention
//! (`int f(const casadi_real** arg, casadi_real** res, casadi_int* iw, casadi_real* w, int mem)`,
//! work sizes from `f_work`; `casadi_real` is `double`, `casadi_int` is `long long`).
//!
//! `build.rs` exports the C from the current descriptions and compiles it on every build, so it
//! cannot be stale.

include!(concat!(env!("OUT_DIR"), "/casadi_ffi.rs"));

/// One exported CasADi function: `<case>_<function>_<form>` in C.
pub struct CasadiFunction {
    /// The case (module) name, `chain_n3`.
    pub case: &'static str,
    /// `inverse_dynamics`, `mass_matrix`, …
    pub function: &'static str,
    /// `ad` (the Lagrangian differentiated) or `ne` (Newton–Euler recursion in SX).
    pub form: &'static str,
    /// Number of inputs, each a vector of DOF entries.
    pub inputs: usize,
    /// Number of output entries (dense, matrices column-major).
    pub outputs: usize,
    eval: unsafe extern "C" fn(*const *const f64, *const *mut f64, *mut i64, *mut f64, i32) -> i32,
    work: unsafe extern "C" fn(*mut i64, *mut i64, *mut i64, *mut i64) -> i32,
}

/// The exported function `function` of `case` in `form`, if there is one.
pub fn find(case: &str, function: &str, form: &str) -> Option<&'static CasadiFunction> {
    FUNCTIONS.iter().find(|f| f.case == case && f.function == function && f.form == form)
}

/// A CasADi function with its work arrays, allocated once.
pub struct Evaluator {
    function: &'static CasadiFunction,
    dof: usize,
    arg: Vec<*const f64>,
    res: Vec<*mut f64>,
    iw: Vec<i64>,
    w: Vec<f64>,
    out: Vec<f64>,
}

impl Evaluator {
    /// Allocates the work arrays `function` asks for; `dof` is the length of each input.
    pub fn new(function: &'static CasadiFunction, dof: usize) -> Evaluator {
        let (mut sz_arg, mut sz_res, mut sz_iw, mut sz_w) = (0i64, 0i64, 0i64, 0i64);
        // SAFETY: `work` only writes the four sizes through the pointers, which are valid.
        let status = unsafe { (function.work)(&mut sz_arg, &mut sz_res, &mut sz_iw, &mut sz_w) };
        assert_eq!(status, 0, "{}_{}_{}_work failed", function.case, function.function, function.form);
        let size = |n: i64| usize::try_from(n).unwrap_or(0);
        Evaluator {
            function,
            dof,
            arg: vec![std::ptr::null(); size(sz_arg).max(function.inputs)],
            res: vec![std::ptr::null_mut(); size(sz_res).max(1)],
            iw: vec![0; size(sz_iw)],
            w: vec![0.0; size(sz_w)],
            out: vec![0.0; function.outputs],
        }
    }

    /// Evaluates the function at `inputs` (each of length DOF); the output, dense, matrices
    /// column-major.
    #[inline]
    pub fn call(&mut self, inputs: &[&[f64]]) -> &[f64] {
        assert!(inputs.len() == self.function.inputs && inputs.iter().all(|input| input.len() == self.dof));
        for (slot, input) in self.arg.iter_mut().zip(inputs) {
            *slot = input.as_ptr();
        }
        self.res[0] = self.out.as_mut_ptr();
        // SAFETY: `arg` holds `inputs` pointers to DOF values each (checked above) and at least
        // `sz_arg` slots, `res` one output of `outputs` values and at least `sz_res` slots, and
        // `iw`, `w` the sizes `_work` reported, as CasADi's calling convention requires.
        let status = unsafe {
            (self.function.eval)(self.arg.as_ptr(), self.res.as_ptr(), self.iw.as_mut_ptr(), self.w.as_mut_ptr(), 0)
        };
        debug_assert_eq!(status, 0);
        &self.out
    }
}

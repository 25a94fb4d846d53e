//! The bundled robots of `robots/`, generated at build time by `eomgen-codegen`.

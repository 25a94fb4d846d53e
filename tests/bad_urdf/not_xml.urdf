This is not a robot description.
name = "arm"

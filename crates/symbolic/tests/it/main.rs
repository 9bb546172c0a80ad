//! pfaff-symbolic's integration tests as one binary. Each module was a test file.

mod robots;
mod simplify;

//! End-to-end tests of the `nao-cpg` command; the tests live in `tests/*.rs`
//! beside this file and run the release binary in temporary directories.

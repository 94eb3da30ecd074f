# The verification harness and the `sphv` command line (later issues).

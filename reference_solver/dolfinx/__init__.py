"""The dolfinx backend (Debian's python3-dolfinx 0.5, PETSc, MPI): a second implementation of
the suite's problems, and the scale-out path. Imported only where dolfinx is installed."""

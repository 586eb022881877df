"""coupling.results: HDF5 result archives (written as they go, finished atomically), CSV export,
plots and free-surface animations read back from those archives."""

"""coupling.results: HDF5 result archives (written as they go, finished atomically) and read
back. What a user looks at from them (plots, animations, CSV export) is ``coupling.views``."""

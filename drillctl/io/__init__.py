"""Result files around the numerical core: HDF5 traces (:mod:`.traces`, needs h5py) and CSV
summaries (:mod:`.summary`). Nothing heavy is imported here: import the submodule you need."""

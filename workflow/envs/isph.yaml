# Software of every rule, for `snakemake --use-conda` (the README's plain pip install is the
# tested way; this file documents the same stack for conda users).
channels:
  - conda-forge
dependencies:
  - python=3.11
  - numpy
  - scipy
  - numba
  - xarray
  - netcdf4
  - pandas
  - matplotlib
  - pyyaml
  - pip
  - pip:
      - -e ../..

# Software of every rule (used with `snakemake --use-conda`; without it the rules run in
# the environment where the project was pip-installed, see pyproject.toml).
channels:
  - conda-forge
dependencies:
  - python=3.11
  - pip
  - pip:
      - "lammps[mpi]==2025.7.22.4.0"
      - freud-analysis>=3.1
      - pynauty>=2.8
      - numpy>=1.26
      - scipy>=1.11
      - pandas>=2.1
      - matplotlib>=3.8
      - jsonschema>=4.0
      - pyyaml>=6.0

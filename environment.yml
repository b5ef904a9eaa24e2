# conda / Binder environment.  The exact versions used in CI are in requirements-lock.txt.
name: parachute
channels:
  - conda-forge
dependencies:
  - python=3.11
  - numpy
  - scipy
  - sympy
  - pandas
  - matplotlib
  - pyarrow
  - tqdm
  - salib
  - numba
  - nodejs
  - pip
  - pip:
      - -r requirements-lock.txt
      - -e .

# The same pinned set as envs/requirements.txt, as a conda environment:
#   conda env create -f envs/environment.yaml && conda activate armswing
#   pip install -e . --no-deps            # the armswing package itself (from the repo root)
#   snakemake --cores 2
# The whole workflow runs in this one environment (the rules carry no per-rule `conda:`
# directive; see README, "snakemake --lint"). Keep the pins equal to envs/requirements.txt
# (tests/test_config.py checks this).
name: armswing
channels:
  - conda-forge
  - nodefaults
dependencies:
  - python=3.11
  - pip
  - pip:
      - torch==2.13.0
      - mujoco==4.0.1
      - gymnasium==1.4.0
      - numpy==2.4.6
      - pandas==3.1.2
      - pyarrow==26.0.1
      - scipy==1.17.1
      - matplotlib==3.11.2
      - jinja2==3.1.6
      - pyyaml==6.0.4
      - jsonschema==4.26.0
      - tqdm==4.70.1
      - snakemake==9.27.1
      - snakemake-executor-plugin-slurm==2.8.0
      - optuna==5.1.0
      - pytest==9.2.0
      - pytest-xdist==3.8.0
      - execnet==2.1.2
      - ruff==0.17.7
      - imageio==2.38.2

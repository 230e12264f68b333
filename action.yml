# A composite GitHub Action: validate robot parameter files and FLASH images with p2cfg.
# Every problem becomes an annotation on its file and line (p2cfg validate --format github);
# the step fails when any file is invalid.  Usage (README, "In CI"):
#
#   - uses: actions/checkout@v4
#   - uses: OWNER/p2cfg@v0.1.0
#     with:
#       paths: params/ my-robots/
name: p2cfg validate
description: >-
  Validate Pioneer-family robot parameter files (ARIA's params, as YAML) and FLASH images
  against p2cfg's JSON Schemas, with GitHub annotations for every problem.
branding:
  icon: check-square
  color: blue
inputs:
  paths:
    description: >-
      Files and directories to validate, separated by spaces or newlines (directories are
      searched for *.yaml and *.yml).
    required: false
    default: params/
  python-version:
    description: >-
      Python to set up with actions/setup-python (3.10 or newer); empty to use the runner's
      python3 as it is.
    required: false
    default: "3.12"
runs:
  using: composite
  steps:
    - if: inputs.python-version != ''
      uses: actions/setup-python@v5
      with:
        python-version: ${{ inputs.python-version }}
    - name: Install p2cfg
      shell: bash
      run: |
        # a virtual environment of its own: works on a system Python that refuses
        # 'pip install' (PEP 668) and leaves the job's own packages alone
        python3 -m venv "$RUNNER_TEMP/p2cfg-venv" || python -m venv "$RUNNER_TEMP/p2cfg-venv"
        if [ "$RUNNER_OS" = Windows ]; then bin="$RUNNER_TEMP/p2cfg-venv/Scripts"; else bin="$RUNNER_TEMP/p2cfg-venv/bin"; fi
        "$bin/python" -m pip install --quiet --disable-pip-version-check "$GITHUB_ACTION_PATH"
        echo "P2CFG_BIN=$bin" >> "$GITHUB_ENV"
    - name: p2cfg validate
      shell: bash
      env:
        P2CFG_PATHS: ${{ inputs.paths }}
      run: |
        # the paths are split on whitespace, never evaluated by the shell
        read -r -d '' -a paths <<< "$P2CFG_PATHS" || true
        if [ "${#paths[@]}" -eq 0 ]; then
          echo "::error::p2cfg validate: the 'paths' input is empty"
          exit 2
        fi
        "$P2CFG_BIN/p2cfg" validate --format github -- "${paths[@]}"

# The documentation site: `make docs` builds it into site/ with warnings as errors (offline).
site_name: RMBench on Stable-Baselines3
site_description: Deep RL on robotic manipulation from pixels (RMBench), on Stable-Baselines3
docs_dir: docs
site_dir: site
strict: true
theme:
  name: readthedocs
  navigation_depth: 3
nav:
  - Home: index.md
  - Tasks: tasks.md
  - Training: training.md
  - DrQ-v2: drqv2.md
  - Benchmark your own algorithm: plugins.md
  - Tuning: tuning.md
  - Sweeps: sweeps.md
  - Tracking: tracking.md
  - Evaluation: evaluation.md
  - Reports: reports.md
  - Results: results.md
  - Measured here: speed.md
  - Status in detail: status.md
  - What every command promises: promises.md
  - Protocol: protocol.md
  - Development: development.md
  - API reference:
      - harness: api/harness.md
      - wrappers: api/wrappers.md
      - drqv2: api/drqv2.md
      - vpg: api/vpg.md
validation:
  omitted_files: warn
  absolute_links: warn
  unrecognized_links: warn
  anchors: warn
plugins:
  - search
  - mkdocstrings:
      handlers:
        python:
          paths: [.]
          options:
            docstring_style: sphinx
            show_source: false
            show_root_heading: true
            members_order: source
            filters: ["!^_"]
            show_if_no_docstring: false

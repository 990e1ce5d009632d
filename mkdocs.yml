# The documentation site: `make docs` builds it into site/ with `mkdocs build --strict` (the `docs` extra:
# pip install -e ".[docs]"). Everything it needs is in this repository: MathJax is vendored under
# docs/javascripts/mathjax/ (no CDN), the API pages are generated from the docstrings by mkdocstrings.
site_name: grasp-opt
site_description: Robot grasp synthesis from partial point clouds (Saxena, Wong & Ng 2008) with Pinocchio, coal, CasADi and MuJoCo
docs_dir: docs
site_dir: site
use_directory_urls: false  # the built site opens from the file system (file://.../site/index.html)
strict: true

theme:
  name: material
  features:
    - navigation.sections
    - navigation.top
    - content.code.copy
    - search.highlight
  palette:
    primary: indigo

nav:
  - Home: index.md
  - Tutorials:
      - Plan on your own depth frame: tutorials/own_depth_frame.md
      - Plan on real sensor files: tutorials/real_sensor_files.md
      - Bring your own robot and hand: tutorials/own_robot.md
      - Sampling against refinement: tutorials/sampling_vs_refinement.md
      - Make a dataset, train, evaluate: tutorials/dataset_and_training.md
      - Run the benchmarks, read the tables: tutorials/benchmarks.md
  - Guides:
      - Observations: observations.md
      - Robots (folder format, your own robot): robots.md
      - Placing a robot (frames, reach): placement.md
      - Training the models: training.md
      - The harness: harness.md
      - "Bad inputs: what happens": bad_inputs.md
  - The method:
      - The mathematics: math.md
      - The method, stage by stage: method.md
      - Architecture and contracts: architecture.md
      - Splits and decisions: decisions.md
      - Results (generated): results.md
  - API reference:
      - grasp_opt: api/grasp_opt.md
      - kinematics: api/kinematics.md
      - sim: api/sim.md

markdown_extensions:
  - admonition
  - attr_list
  - tables
  - toc:
      permalink: true
  - pymdownx.arithmatex:
      generic: true
  - pymdownx.highlight
  - pymdownx.superfences
  - pymdownx.details

extra_css:
  - stylesheets/extra.css

extra_javascript:
  - javascripts/mathjax-config.js
  - javascripts/mathjax/tex-svg.js

hooks:
  - docs/hooks/sphinx_roles.py  # the docstrings' :class:/:func: roles as code

plugins:
  - search
  - mkdocstrings:
      default_handler: python
      handlers:
        python:
          paths: [.]
          options:
            docstring_style: google
            docstring_options:
              warn_missing_types: false  # many signatures are unannotated; the docstrings give frames and units
            show_source: false
            show_root_heading: true
            show_root_full_path: true
            members_order: source
            heading_level: 2
            merge_init_into_class: true
            show_signature_annotations: true
            separate_signature: true
            show_if_no_docstring: true
            filters: ["!^_"]  # not __all__ and other dunders

exclude_docs: |
  javascripts/mathjax/LICENSE
  hooks/

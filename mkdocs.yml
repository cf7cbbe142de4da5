site_name: urdfkit
site_description: Typed, lossless URDF parsing, batched forward kinematics and Denavit-Hartenberg extraction in pure Python.
repo_name: urdfkit
docs_dir: docs
site_dir: site
strict: true

theme:
  name: material
  features:
    - content.code.copy
    - navigation.sections
    - navigation.top
    - search.highlight
  palette:
    - scheme: default
      primary: indigo
      accent: indigo

# The docs build generates the images (docs/images/generated/) and checks the
# diagnostic-code table of errors.md against urdfkit.errors.CODES.
hooks:
  - docs/_hooks.py

exclude_docs: |
  _*.py
  __pycache__/

nav:
  - Home: index.md
  - Getting started: getting-started.md
  - URDF concepts: concepts.md
  - Loading, checking, writing: loading.md
  - Editing robots: editing.md
  - Writing, linting, fixing: writing.md
  - Forward kinematics: kinematics.md
  - DH tables: dh.md
  - Inverse kinematics: ik.md
  - xacro: xacro.md
  - Plotting: plotting.md
  - MuJoCo (MJCF): mjcf.md
  - Viewer in the browser: viewer.md
  - Testing your URDF: testing.md
  - Errors and policies: errors.md
  - Trust and hostile input: trust.md
  - Compatibility with urdfdom: compatibility.md
  - Differences from urdfdom: urdfdom.md
  - Comparison with other libraries: comparison.md
  - Benchmarks: benchmarks.md
  - Architecture: architecture.md
  - API reference: api.md

markdown_extensions:
  - admonition
  - attr_list
  - tables
  - toc:
      permalink: true
  - pymdownx.details
  - pymdownx.highlight
  - pymdownx.superfences
  - pymdownx.snippets:
      base_path: [!relative $config_dir]
      check_paths: true

plugins:
  - search
  - autorefs
  - mkdocstrings:
      handlers:
        python:
          paths: [src]
          options:
            docstring_style: google
            show_source: false
            show_root_heading: true
            show_root_full_path: true
            show_signature_annotations: true
            separate_signature: true
            signature_crossrefs: true
            line_length: 88
            show_symbol_type_heading: true
            show_symbol_type_toc: true
            members_order: source
            merge_init_into_class: true
            filters: ["!^_"]

validation:
  omitted_files: warn
  absolute_links: warn
  unrecognized_links: warn
  anchors: warn

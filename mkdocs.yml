site_name: rodbench
site_description: Inverse design of planar clamped-free elastic rods under gravity, and a benchmark of optimisation methods on it.
docs_dir: docs
strict: true

theme:
  name: material
  features:
    - navigation.sections
    - navigation.top
    - content.code.copy
  palette:
    - scheme: default
      toggle:
        icon: material/brightness-7
        name: Dark mode
    - scheme: slate
      toggle:
        icon: material/brightness-4
        name: Light mode

nav:
  - Home: index.md
  - Getting started: getting-started.md
  - 'Tutorial: design a rod': tutorial/design-a-rod.md
  - User guide:
      - The model: guide/model.md
      - Command line: guide/command-line.md
      - Python API: guide/python-api.md
      - Budgets: guide/budgets.md
      - Tuning: guide/tuning.md
      - Hard targets: guide/hard-targets.md
      - Making a design: guide/making.md
      - Scenes: guide/scenes.md
      - Magnetic rods: guide/magnetic.md
      - Performance: guide/performance.md
      - Reference report: guide/reference-report.md
      - Other frameworks: guide/interop.md
      - Extending rodbench: guide/extending.md
      - Results schema: guide/results-schema.md
      - On a cluster: guide/clusters.md
      - Layout: guide/layout.md
  - Physics: physics.md
  - API reference: api.md

extra_css:
  - stylesheets/extra.css

extra_javascript:
  - javascripts/copy-code.js

hooks:
  - docs/hooks.py

exclude_docs: |
  *.py

validation:
  omitted_files: warn
  absolute_links: warn
  unrecognized_links: warn
  anchors: warn

markdown_extensions:
  - admonition
  - tables
  - toc:
      permalink: true
  - pymdownx.highlight
  - pymdownx.superfences

plugins:
  - search
  - mkdocstrings:
      default_handler: python
      handlers:
        python:
          options:
            extensions:
              - docs/griffe_imports.py:InspectedImports
            docstring_style: numpy
            show_root_heading: true
            show_root_full_path: false
            show_source: false
            show_signature_annotations: true
            separate_signature: true
            members_order: source
            filters: ["!^_"]
            heading_level: 3

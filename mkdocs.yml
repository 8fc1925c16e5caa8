site_name: doc-aero
site_description: Minimum direct-operating-cost cruise airspeeds and routes for electric and hybrid-electric aircraft
repo_name: doc-aero
docs_dir: docs
site_dir: site
use_directory_urls: false   # the built site opens from the file system too
strict: true
exclude_docs: |
  gen/

theme:
  name: material
  font: false          # no Google Fonts download: the build and the site work offline
  features:
    - navigation.sections
    - navigation.top
    - content.code.copy
    - search.highlight

hooks:
  - docs/gen/hooks.py

plugins:
  - search
  - mkdocstrings:
      default_handler: python
      handlers:
        python:
          options:
            docstring_style: numpy
            show_source: false
            show_root_heading: true
            show_root_full_path: false
            heading_level: 3
            members_order: source
            filters: ["!^_"]

markdown_extensions:
  - admonition
  - attr_list
  - tables
  - toc:
      permalink: true
  - pymdownx.superfences
  - pymdownx.details

validation:
  links:
    not_found: warn
    anchors: warn
    absolute_links: info
    unrecognized_links: warn

nav:
  - Home: index.md
  - Getting started: getting-started.md
  - Commands:
      - solve: solve.md
      - plan: plan.md
      - sweep: sweep.md
      - validate: validate.md
      - schema: schema.md
      - Exit codes and errors: errors.md
  - Configs:
      - Writing configs: configs.md
      - Config reference (generated): config-reference.md
  - Physics:
      - Physics and solver: physics.md
      - Reproducing the paper: paper.md
      - Paper notes and errata: paper-notes.md
      - The whole flight: whole-flight.md
  - Real cities: real-cities.md
  - Wind: wind.md
  - Real weather: weather.md
  - Sweeps and clusters: sweeps.md
  - Python API: api.md
  - Performance: performance.md
  - What doc-aero guarantees: guarantees.md
  - Known limits: limits.md
  - Contributing:
      - Architecture: architecture.md
      - Development and tests: development.md
      - Mutation audit: mutation-audit.md
      - Changelog of measurements: changelog.md

site_name: sds_ompl
site_description: Six-Direction Search (Li et al., Sensors 2024) as an OMPL planner, with exact clearance and a benchmark harness
repo_url: ""
docs_dir: docs
site_dir: site
strict: true
exclude_docs: |
  hooks.py

theme:
  name: material
  font: false          # no fonts from the network: the site reads offline
  features:
    - navigation.sections
    - content.code.copy
  palette:
    - scheme: default

nav:
  - Home: index.md
  - Guide:
      - Command line: cli.md
      - Scene format: scenes.md
      - Using SDS in your OMPL code: ompl-usage.md
      - The benchmark: benchmark.md
      - The RV-2F-D arm: arm.md
      - Viewer and report: viz.md
  - How it works:
      - The energy model: energy.md
      - Collision and clearance: clearance.md
      - SDS internals: sds.md
      - IRRT: irrt.md
      - Notes on the OMPL 2.0.1 wheel: ompl-wheel.md
      - Architecture: architecture.md
  - Results:
      - The paper's Tables 1-3: paper-tables.md
      - SDS against its peers: peers.md
      - SDS at scale: scaling.md
      - Mesh worlds: mesh-worlds.md
      - All result tables: results.md
  - API reference:
      - sds_ompl: api/index.md
      - core: api/core.md
      - geometry: api/geometry.md
      - scene: api/scene.md
      - planners: api/planners.md
      - robots: api/robots.md
      - query: api/query.md
      - viz: api/viz.md
      - bench: api/bench.md

markdown_extensions:
  - admonition
  - tables
  - toc:
      permalink: true
  - pymdownx.superfences
  - pymdownx.snippets:
      base_path: [docs]
      check_paths: true

hooks:
  - docs/hooks.py

plugins:
  - search
  - mkdocstrings:
      default_handler: python
      handlers:
        python:
          paths: [.]
          options:
            docstring_style: numpy
            show_source: false
            show_root_heading: true
            members_order: source
            filters: ["!^_"]
            show_if_no_docstring: false
            merge_init_into_class: true
            docstring_section_style: list
            separate_signature: true
            show_signature_annotations: true

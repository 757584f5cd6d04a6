# The documentation site: `mkdocs build --strict` (any warning, e.g. a broken link, fails the build).
# Reference, verification and benchmark pages are generated at build time (docs/hooks/generate.py, sphv/docgen.py).
site_name: sphv
site_description: Verification-first SPH for thermo-mechanics with phase change
docs_dir: docs
site_dir: build/site
strict: true
theme:
  name: material
  features:
    - navigation.sections
    - navigation.indexes
    - content.code.copy
    - search.suggest
hooks:
  - docs/hooks/generate.py
exclude_docs: |
  hooks/
  data/
  figures/*.py
  figures/*.json
validation:
  omitted_files: warn
  absolute_links: warn
  unrecognized_links: warn
  anchors: warn
markdown_extensions:
  - admonition
  - attr_list
  - md_in_html
  - tables
  - toc:
      permalink: true
  - pymdownx.arithmatex:
      generic: true
  - pymdownx.superfences
  - pymdownx.details
extra_javascript:
  - javascripts/mathjax.js
  - https://cdn.jsdelivr.net/npm/mathjax@3/es5/tex-mml-chtml.js
plugins:
  - search
  - mkdocstrings:
      handlers:
        python:
          paths: [.]
          options:
            docstring_style: null
            show_source: false
            show_root_heading: true
            members_order: source
            filters: ["!^_"]
nav:
  - Home: index.md
  - Getting started: getting-started.md
  - Tutorials:
      - tutorials/index.md
      - Your first drop impact: tutorials/first-impact.md
      - Writing a scene: tutorials/writing-a-scene.md
      - A sweep on Dask: tutorials/sweep.md
      - Restarting a run: tutorials/restart.md
  - How-to:
      - how-to/index.md
      - Add a plug-in from your own package: how-to/plugins.md
      - Choose numerics for an accuracy and a cost: how-to/accuracy-and-cost.md
      - Run and read the verification: how-to/verification.md
  - Reference:
      - reference/index.md
      - Command line: reference/cli.md
      - Scene keys: reference/scene.md
      - Material keys: reference/materials.md
      - Plug-ins: reference/plugins.md
      - Outputs: reference/outputs.md
      - Python API: reference/api.md
  - Explanation:
      - explanation/index.md
      - Design: explanation/design.md
      - SPH forms: explanation/sph.md
      - Heat and phase change: explanation/thermal.md
      - Mechanics: explanation/mechanics.md
      - Surface tension: explanation/surface-tension.md
      - Axisymmetric (r, z): explanation/axisymmetric.md
  - Verification:
      - verification/index.md
      - Convergence of the drop study: verification/convergence.md
  - Benchmarks: benchmarks/index.md
  - References: references.md
  - Journal:
      - journal/index.md
      - "Benchmark history": benchmark_history.md
      - "Status, as the README opened": journal/00-status.md
      - "Setup on a fresh machine (Python ≥ 3.11)": journal/01-setup-on-a-fresh-machine-python-3-11.md
      - "Commands": journal/02-commands.md
      - "Materials and units": journal/03-materials-and-units.md
      - "Architecture: where things go": journal/04-architecture-where-things-go.md
      - "Conduction schemes": journal/05-conduction-schemes.md
      - "Phase change (Stefan)": journal/06-phase-change-stefan.md
      - "Verification: how a result is judged": journal/07-verification-how-a-result-is-judged.md
      - "Verification (conduction)": journal/08-verification-conduction.md
      - "Verification (Stefan)": journal/09-verification-stefan.md
      - "Verification (mechanics)": journal/10-verification-mechanics.md
      - "Verification (pair dissipation: R1)": journal/11-verification-pair-dissipation-r1.md
      - "Verification (particle regularisation and the Taylor-Green vortex: R2)": journal/12-verification-particle-regularisation-and-the-taylor-green-vo.md
      - "Verification (no spurious motion: R3)": journal/13-verification-no-spurious-motion-r3.md
      - "Axisymmetric (r, z) geometry and its verification (A1-A6; in progress)": journal/14-axisymmetric-r-z-geometry-and-its-verification-a1-a6-in-prog.md
      - "Drop study in (r, z): 150 m/s at 16, 32 and 64 per diameter": journal/15-drop-study-in-r-z-150-m-s-at-16-32-and-64-per-diameter.md
      - "Surface tension and its verification (T1-T4)": journal/16-surface-tension-and-its-verification-t1-t4.md
      - "The drop-impact study (`sphv run`)": journal/17-the-drop-impact-study-sphv-run.md
      - "Sweeps on Dask (`sphv sweep`) and the converged study": journal/18-sweeps-on-dask-sphv-sweep-and-the-converged-study.md
      - "Stability (`sphv stress`; issue 16)": journal/19-stability-sphv-stress-issue-16.md
      - "Benchmarks": journal/20-benchmarks.md
      - "Conventions": journal/21-conventions.md
      - "Error bars on every answer (issue 48)": journal/22-error-bars-on-every-answer-issue-48.md

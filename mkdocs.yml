site_name: petri_imitation
site_description: A robot learns a task by watching a person, represents it as a Place/Transition Petri net, and recovers from errors.
docs_dir: docs
site_dir: site
strict: true
use_directory_urls: false
theme:
  name: mkdocs
  navigation_depth: 3
repo_url: ""
edit_uri: ""

markdown_extensions:
  - toc:
      permalink: true
  - admonition
  - tables
  - fenced_code

plugins:
  - search
  - autorefs
  - mkdocstrings:
      default_handler: python
      handlers:
        python:
          paths: ["."]
          options:
            docstring_style: numpy
            show_source: false
            show_root_heading: true
            show_root_full_path: true
            members_order: source
            show_signature_annotations: true
            separate_signature: true
            merge_init_into_class: true
            filters: ["!^_"]
            heading_level: 2

validation:
  nav:
    omitted_files: warn
    not_found: warn
    absolute_links: warn
  links:
    not_found: warn
    anchors: warn
    absolute_links: warn
    unrecognized_links: warn

nav:
  - Getting started: index.md
  - Guides:
      - Learn your own task: guides/learn-your-own-task.md
      - Analyse a PNML file: guides/analyse-a-pnml-file.md
      - Export to TINA, TAPAAL, pm4py: guides/export-to-tina-tapaal-pm4py.md
      - Recovery experiments: guides/recovery-experiments.md
  - Concepts:
      - Architecture: architecture.md
      - Petri nets: petri-nets.md
      - PNML: pnml.md
      - Net formats (PIPE, TINA, LoLA, PNP): formats.md
      - Analysis: analysis.md
      - Structural analysis: analysis-structural.md
      - Properties: properties.md
      - Drawing: drawing.md
      - Motion learning: motion.md
      - The block world: world.md
      - The 3D world (MuJoCo): world3d.md
      - The robot arm: robot.md
      - Perception: vision.md
      - Task learning: task-learning.md
      - Error recovery: recovery.md
      - Plans as nets: planning.md
      - Execution rules: rules.md
      - Plans in the world: plans.md
      - ROS 2: ros.md
  - API reference:
      - petrinet: reference/petrinet.md
      - analysis: reference/analysis.md
      - pnml: reference/pnml.md
      - logic: reference/logic.md
      - drawing: reference/drawing.md
      - states: reference/states.md
      - motion: reference/motion.md
      - vision: reference/vision.md
      - learners: reference/learners.md
      - robot: reference/robot.md
      - world: reference/world.md
      - embodiment: reference/embodiment.md
      - task: reference/task.md
      - recovery: reference/recovery.md
      - verification: reference/verification.md
      - planning: reference/planning.md
      - rules: reference/rules.md
      - ros: reference/ros.md
      - report: reference/report.md
      - demo: reference/demo.md
      - experiments: reference/experiments.md
      - files: reference/files.md
  - Contributing: contributing.md

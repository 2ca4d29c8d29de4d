format: jb-book
root: book/intro
parts:
  - caption: Reproducing the paper
    numbered: true
    chapters:
      - file: notebooks/01_modeling
      - file: notebooks/02_thermal
      - file: notebooks/03_friction
      - file: notebooks/04_optimization
      - file: notebooks/05_figure7
  - caption: Beyond the paper
    numbered: true
    chapters:
      - file: notebooks/06_real_tasks
      - file: notebooks/07_actuator
  - caption: Results and reference
    chapters:
      - file: notebooks/08_scorecard
      - file: notebooks/09_performance
      - file: book/rerun
      - file: book/bench
      - file: book/api
        sections:
          - file: book/api/models
          - file: book/api/design
          - file: book/api/thermal
          - file: book/api/tasks
          - file: book/api/catalogue
          - file: book/api/bench
          - file: book/api/book
      - file: book/references

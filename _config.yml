title: "seadesign: convex spring design for series elastic actuators"
author: the seadesign authors
copyright: "2026"
logo: ""
only_build_toc_files: true
exclude_patterns:
  - ".*"
  - ".*/**"
  - "**/.*"
  - ".venv/**"
  - "_build/**"
  - "runs/**"
  - "benchmarks/**"
  - "tests/**"
  - "data/**"
  - "README.md"
  - "book/_ext/**"

execute:
  execute_notebooks: force
  raise_on_error: true
  timeout: 900
  allow_errors: false

parse:
  myst_enable_extensions:
    - dollarmath
    - amsmath
    - colon_fence

bibtex_bibfiles:
  - book/references.bib

html:
  use_repository_button: false
  use_issues_button: false
  use_edit_page_button: false

sphinx:
  extra_extensions:
    - sphinx.ext.autodoc
    - sphinx.ext.napoleon
    - sphinx-mathjax-offline
    - dedupe_scripts
  local_extensions:
    dedupe_scripts: book/_ext
  config:
    numfig: true
    napoleon_numpy_docstring: true
    napoleon_google_docstring: false
    napoleon_use_ivar: true
    autodoc_member_order: bysource
    autodoc_typehints: none
    bibtex_reference_style: author_year
    suppress_warnings: ["mystnb.unknown_mime_type"]
    html_show_copyright: false
    nb_merge_streams: true
    html_context:
      default_mode: light
    nitpick_ignore_regex:
      # napoleon turns every word of a numpydoc type ("array_like, optional", "default True",
      # "shape (n,)", "DataFrame") into a class reference: words that are no class, and classes of
      # other packages (the book builds offline, without intersphinx), cannot resolve. A class of
      # this package named in full (seadesign.…) must resolve.
      - ["py:class", "(?!seadesign\\.).*"]
      # modules and functions of other packages named in docstrings (no intersphinx offline)
      - ["py:mod", "pint"]
      - ["py:func", "(pandas|numpy)\\..*"]

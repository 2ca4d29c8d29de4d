format: jb-book
root: book/intro
chapters:
  - file: book/api
  - file: book/references

"""The scene outside Python's window: one self-contained HTML page (WebGL2) and its
display in a notebook. `page.page_html` writes the page, `notebook.show` shows it in
Jupyter; `adapter` is the one module that reads the rest of eggscene."""

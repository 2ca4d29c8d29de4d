"""Sphinx extension: drop duplicate inline scripts from every page.

jupyter-book 1.0 with sphinx-thebe 0.3 emits the ``THEBE_JS_URL`` configuration script twice
on every page (once registered with filename ``None``, once with ``''``), which a browser
reports as a console error ("Identifier 'THEBE_JS_URL' has already been declared"). Keeping
the first copy of each identical script fixes it.
"""


def _dedupe(app, pagename, templatename, context, doctree):
    scripts = context.get("script_files")
    if not scripts:
        return
    seen, kept = set(), []
    for js in scripts:
        filename = getattr(js, "filename", js) or ""
        key = (str(filename), repr(sorted(getattr(js, "attributes", {}).items())))
        if key in seen:
            continue
        seen.add(key)
        kept.append(js)
    context["script_files"] = kept


def setup(app):
    app.connect("html-page-context", _dedupe, priority=900)
    return {"parallel_read_safe": True, "parallel_write_safe": True}

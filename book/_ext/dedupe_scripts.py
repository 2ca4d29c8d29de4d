"""Sphinx extension: drop duplicate inline scripts from every page; number figures per unnumbered page.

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




def _per_page_fignumbers(app, env):
    """Unnumbered pages (no section number) count their figures and tables from 1 each.

    Sphinx numbers the figures of every page outside a numbered part with one shared counter,
    so the second unnumbered page's first figure would read "Fig. 2".
    """
    secnumbers = getattr(env, "toc_secnumbers", {})
    for docname, numbers in env.toc_fignumbers.items():
        if secnumbers.get(docname):
            continue
        for figtype, ids in numbers.items():
            ordered = sorted(ids.items(), key=lambda kv: kv[1])
            numbers[figtype] = {fid: (k,) for k, (fid, _) in enumerate(ordered, 1)}
    return []


def setup(app):
    app.connect("html-page-context", _dedupe, priority=900)
    app.connect("env-get-updated", _per_page_fignumbers, priority=900)
    return {"parallel_read_safe": True, "parallel_write_safe": True}

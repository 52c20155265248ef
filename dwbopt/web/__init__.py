"""``dwbopt serve``: the layout in 3-D in a browser, edited live, and the design run from the page.

A Starlette application served by uvicorn on 127.0.0.1 (:mod:`dwbopt.web.app`), whose answers
are computed by the same functions as the command line's (:mod:`dwbopt.web.payloads`; a solve
runs in a process of its own, :mod:`dwbopt.web.jobs`).  The page (``static/``) draws with
three.js and uPlot, vendored here: nothing is fetched from the network at run time.
"""

"""Reports of a run, shared by the CLI (``cli/``) and a sweep (``sweep/``): the summaries
(:mod:`.summary`: what ``summary.json`` says of a solve or a plan), the file formats
(:mod:`.formats`: CSV, JSON and GeoJSON text), the atomic folder writer (:mod:`.folder`: one
run's files all or nothing, ``summary.json`` last) and the figures' matplotlib
(:mod:`.figures`). Nothing here computes physics beyond unit changes for display, and nothing
imports the CLI."""

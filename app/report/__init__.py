"""The Report contract (``report.json``) and what is made from it: errors.csv, frames.csv,
report.html, and the side-by-side, overlay and reference videos."""

"""Experiments at scale (SPEC §6, issue 6): sweep specs, a resumable SQLite results store, local or
Dask execution, survival statistics, and reports beside the thesis's Tables 4.1–4.3.

Public API: :func:`spec.load_spec`, :func:`executor.run_sweep`, :class:`store.ResultStore`,
:func:`store.export_runs`, :func:`statistics.summarise`, :func:`report.write_report`.
"""

"""Result writing around the numerical core: HDF5 traces and CSV summaries."""
from .summary import summary_table, write_summary
from .traces import load_traces, read_attrs, read_traces, write_traces

__all__ = ["write_traces", "read_traces", "read_attrs", "load_traces", "summary_table", "write_summary"]

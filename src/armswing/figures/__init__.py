"""Paper figures drawn from the Parquet and JSON outputs."""

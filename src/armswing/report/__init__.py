"""The HTML report beside the paper's numbers."""

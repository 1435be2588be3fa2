"""Console scripts (faces over the library)."""

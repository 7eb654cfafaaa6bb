# (filled by the geometry test suite)

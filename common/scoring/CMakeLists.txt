orcamesh_library(scoring SOURCES src/series.cpp src/scoring.cpp DEPS orcamesh::geometry)
orcamesh_test(scoring_test SOURCES test/series_test.cpp test/scoring_test.cpp DEPS orcamesh::scoring LABELS core)

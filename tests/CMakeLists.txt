# Whole-system tests: scenarios through real processes, checked against ground truth.

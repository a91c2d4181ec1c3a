"""Comparing two labelings of the same points (segmentation against ground truth, vcm against GUDHI)."""
import numpy as np


def adjusted_rand_index(a, b):
    """Hubert–Arabie adjusted Rand index of two labelings."""
    a = np.unique(a, return_inverse=True)[1]
    b = np.unique(b, return_inverse=True)[1]
    table = np.zeros((a.max() + 1, b.max() + 1), dtype=np.int64)
    np.add.at(table, (a, b), 1)
    comb = lambda x: x * (x - 1) / 2.0
    index = comb(table).sum()
    rows, cols = comb(table.sum(1)).sum(), comb(table.sum(0)).sum()
    expected = rows * cols / comb(len(a))
    maximum = (rows + cols) / 2.0
    return 1.0 if maximum == expected else (index - expected) / (maximum - expected)

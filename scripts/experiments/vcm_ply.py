"""Read the PLY files written by vcm (binary little/big endian or ASCII, one vertex element)
into a dict of NumPy arrays keyed by property name. Shared by scripts/experiments/paper_*.py."""
import numpy as np

_TYPES = {"char": "i1", "int8": "i1", "uchar": "u1", "uint8": "u1", "short": "i2", "int16": "i2",
          "ushort": "u2", "uint16": "u2", "int": "i4", "int32": "i4", "uint": "u4", "uint32": "u4",
          "float": "f4", "float32": "f4", "double": "f8", "float64": "f8"}


def read_ply(path):
    with open(path, "rb") as f:
        if f.readline().strip() != b"ply":
            raise ValueError(f"{path}: not a PLY file")
        fmt, count, props = None, None, []
        while True:
            line = f.readline()
            if not line:
                raise ValueError(f"{path}: no end_header")
            words = line.decode("ascii", "replace").split()
            if not words:
                continue
            if words[0] == "format":
                fmt = words[1]
            elif words[0] == "element":
                if words[1] != "vertex" and count is not None:
                    break
                count = int(words[2])
            elif words[0] == "property" and words[1] != "list":
                props.append((words[2], _TYPES[words[1]]))
            elif words[0] == "end_header":
                break
        if fmt == "ascii":
            table = np.loadtxt(f, max_rows=count, ndmin=2)
            return {name: table[:, i] for i, (name, _) in enumerate(props)}
        order = "<" if fmt == "binary_little_endian" else ">"
        dtype = np.dtype([(name, order + t) for name, t in props])
        data = np.frombuffer(f.read(dtype.itemsize * count), dtype=dtype, count=count)
        return {name: data[name].astype(np.float64) for name, _ in props}


def columns(table, *names):
    return np.column_stack([table[n] for n in names])

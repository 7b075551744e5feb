"""The bytes UploadPlan streams for a PlanRequest: the header (everything but the mesh, the
layout, total size, SHA-256) and then chunks of at most 1 MiB (the largest the server accepts).

Packed arrays travel as #V * 3 little-endian doubles followed by #F * 3 little-endian uint32
indices (UploadHeader.arrays); a mesh file travels as its bytes (UploadHeader.file).
"""

import hashlib
import struct
import sys
from array import array

CHUNK_BYTES = 1 << 20


def has_upload(pb2):
    return "UploadHeader" in pb2.DESCRIPTOR.message_types_by_name


def _packed_arrays(arrays):
    coordinates = array("d", arrays.coordinates)
    indices = array("I")
    if indices.itemsize != 4:  # "I" is 4 bytes on every platform FreeCAD runs on; be sure
        raise ValueError("no 32-bit unsigned array type")
    indices.extend(arrays.indices)
    if sys.byteorder != "little":
        coordinates.byteswap()
        indices.byteswap()
    return coordinates.tobytes() + indices.tobytes()


def messages(pb2, request):
    """(UploadHeader-carrying first message, then chunk messages) for `request` (a PlanRequest)."""
    header = pb2.UploadHeader()
    header.request.CopyFrom(request)
    header.request.ClearField("mesh")
    which = request.mesh.WhichOneof("source")
    if which == "file":
        data = request.mesh.file.data
        header.file.format = request.mesh.file.format
        header.file.name = request.mesh.file.name
    elif which == "arrays":
        n = len(request.mesh.arrays.coordinates)
        m = len(request.mesh.arrays.indices)
        if n % 3 or m % 3:
            raise ValueError("mesh arrays are not triples")
        data = _packed_arrays(request.mesh.arrays)
        header.arrays.vertices = n // 3
        header.arrays.faces = m // 3
    else:
        raise ValueError("the request has no mesh")
    header.total_size = len(data)
    header.sha256 = hashlib.sha256(data).digest()
    yield pb2.UploadRequest(header=header)
    for start in range(0, len(data), CHUNK_BYTES):
        yield pb2.UploadRequest(chunk=data[start : start + CHUNK_BYTES])


def unpack_arrays(data, vertices, faces):
    """The inverse of the arrays layout (for tests): (coordinates, indices) as lists."""
    coordinates = list(struct.unpack_from(f"<{3 * vertices}d", data, 0))
    indices = list(struct.unpack_from(f"<{3 * faces}I", data, 24 * vertices))
    return coordinates, indices

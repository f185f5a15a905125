"""The generated stubs (sextant_client/v1, made at build/install time by build_stubs.py)."""

try:
    from .v1 import sextant_pb2 as pb, sextant_pb2_grpc as pb_grpc  # noqa: F401
except ImportError as e:  # a source tree without its build step
    if getattr(e, "name", "") not in ("sextant_client.v1", "sextant_client.v1.sextant_pb2",
                                       "sextant_client.v1.sextant_pb2_grpc"):
        raise
    raise ImportError(
        "sextant_client's gRPC stubs (sextant_client/v1) are missing: they are generated from "
        "proto/sextant/v1/sextant.proto when the package is built. Install it "
        "(pip install clients/python), or build the CMake target sextant_python_client and put "
        "its output folder on PYTHONPATH") from e

__all__ = ["pb", "pb_grpc"]

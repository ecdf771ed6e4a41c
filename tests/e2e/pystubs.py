"""quadify.v1's Python messages and stubs, generated with protoc into a scratch folder (grpcio's defaults apply)."""
import importlib
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
PROTO_ROOT = os.path.normpath(os.path.join(HERE, "..", "..", "proto"))


def load(out_dir):
    """Returns (quadify_pb2, quadify_pb2_grpc) built from proto/quadify/v1/quadify.proto into out_dir."""
    os.makedirs(out_dir, exist_ok=True)
    subprocess.run(["protoc", f"-I{PROTO_ROOT}", f"--python_out={out_dir}", f"--grpc_python_out={out_dir}",
                    "--plugin=protoc-gen-grpc_python=/usr/bin/grpc_python_plugin",
                    os.path.join(PROTO_ROOT, "quadify", "v1", "quadify.proto")], check=True)
    sys.path.insert(0, out_dir)
    return (importlib.import_module("quadify.v1.quadify_pb2"), importlib.import_module("quadify.v1.quadify_pb2_grpc"))

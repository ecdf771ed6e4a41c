"""TLS, client certificates and bearer tokens, against a server started with --tls-cert, --tls-client-ca and
--auth-token-file; the certificates are made for the test by tests/support/make_test_certs.sh."""

import os
import subprocess
from pathlib import Path

import grpc
import pytest

import quadify
from conftest import grid_mesh

_MESH = grid_mesh(3, 3)


@pytest.fixture(scope="module")
def certs(tmp_path_factory):
    repo = Path(os.environ.get("QUADIFY_REPO", Path(__file__).resolve().parents[2]))
    directory = tmp_path_factory.mktemp("certs")
    subprocess.run(["bash", repo / "tests" / "support" / "make_test_certs.sh", directory], check=True, timeout=60)
    return directory


@pytest.fixture(scope="module")
def tokens(tmp_path_factory):
    path = tmp_path_factory.mktemp("tokens") / "tokens"
    path.write_text("# accepted tokens\nfirst-token\nsecond-token\n")
    return path


def _converts(client):
    return len(client.convert(*_MESH).quads) == 9


def _code_of(client):
    with pytest.raises(quadify.ConversionError) as caught:
        client.convert(*_MESH)
    return caught.value.code


def test_tls_server_is_reached_with_its_ca_only(start_server, certs):
    server = start_server("--tls-cert", certs / "server.pem", "--tls-key", certs / "server.key")
    with quadify.Client(server.address, tls_ca=certs / "ca.pem", timeout=20) as client:
        assert _converts(client)
    with quadify.Client(server.address, tls_ca=(certs / "ca.pem").read_bytes(), tls_server_name="localhost",
                        timeout=20) as client:  # PEM bytes, and the certificate checked against another name
        assert _converts(client)
    with quadify.Client(server.address, tls_ca=certs / "other_ca.pem", timeout=20) as client:
        assert _code_of(client) == grpc.StatusCode.UNAVAILABLE  # a certificate it does not trust
    with quadify.Client(server.address, timeout=20) as client:
        assert _code_of(client) == grpc.StatusCode.UNAVAILABLE  # plaintext to a TLS port


def test_client_certificates_are_required_by_mtls(start_server, certs):
    server = start_server("--tls-cert", certs / "server.pem", "--tls-key", certs / "server.key",
                          "--tls-client-ca", certs / "ca.pem")
    with quadify.Client(server.address, tls_ca=certs / "ca.pem", tls_cert=certs / "client.pem",
                        tls_key=certs / "client.key", timeout=20) as client:
        assert _converts(client)
    with quadify.Client(server.address, tls_ca=certs / "ca.pem", timeout=20) as client:
        assert _code_of(client) == grpc.StatusCode.UNAVAILABLE
    with quadify.Client(server.address, tls_ca=certs / "ca.pem", tls_cert=certs / "other_client.pem",
                        tls_key=certs / "other_client.key", timeout=20) as client:
        assert _code_of(client) == grpc.StatusCode.UNAVAILABLE
    with pytest.raises(ValueError, match="go together"):
        quadify.Client(server.address, tls_ca=certs / "ca.pem", tls_cert=certs / "client.pem")


def test_tokens_are_checked_and_health_stays_open(start_server, tokens):
    server = start_server("--auth-token-file", tokens, "--allow-insecure-tokens")
    for token in ("first-token", "second-token"):
        with quadify.Client(server.address, token=token, timeout=20) as client:
            assert _converts(client)
    for token in (None, "third-token"):
        with quadify.Client(server.address, token=token, timeout=20) as client:
            assert _code_of(client) == grpc.StatusCode.UNAUTHENTICATED
            assert client.health() == "SERVING"


def test_tls_and_a_token_together(start_server, certs, tokens):
    server = start_server("--tls-cert", certs / "server.pem", "--tls-key", certs / "server.key",
                          "--auth-token-file", tokens)
    with quadify.Client(server.address, tls_ca=certs / "ca.pem", token="second-token", timeout=20) as client:
        assert _converts(client)
    with quadify.Client(server.address, tls_ca=certs / "ca.pem", timeout=20) as client:
        assert _code_of(client) == grpc.StatusCode.UNAUTHENTICATED


def test_token_from_a_file_or_the_environment(start_server, tokens, tmp_path, monkeypatch):
    server = start_server("--auth-token-file", tokens, "--allow-insecure-tokens")
    token_file = tmp_path / "token"
    token_file.write_text("second-token\n")
    with quadify.Client(server.address, token_file=token_file, timeout=20) as client:
        assert _converts(client)
    monkeypatch.setenv("QUADIFY_TOKEN", "first-token")
    with quadify.Client(server.address, timeout=20) as client:
        assert _converts(client)
    token_file.write_text("\n")
    with pytest.raises(ValueError, match="holds no token"):
        quadify.Client(server.address, token_file=token_file)


def test_tls_files_from_the_environment(start_server, certs, monkeypatch):
    server = start_server("--tls-cert", certs / "server.pem", "--tls-key", certs / "server.key",
                          "--tls-client-ca", certs / "ca.pem")
    monkeypatch.setenv("QUADIFY_TLS_CA", str(certs / "ca.pem"))
    monkeypatch.setenv("QUADIFY_TLS_CERT", str(certs / "client.pem"))
    monkeypatch.setenv("QUADIFY_TLS_KEY", str(certs / "client.key"))
    with quadify.Client(server.address, timeout=20) as client:
        assert _converts(client)

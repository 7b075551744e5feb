"""Certificates for the Python tests of TLS, made at test time with the openssl command line
(Debian's `openssl`, scripts/install-deps.sh): a CA, and leaf certificates signed by it for a
server on 127.0.0.1 / localhost or for a client, P-256 keys, valid two days. Nothing is committed,
so nothing expires or leaks. The C++ tests have the same in tests/server/test_certificates.h."""
import os
import subprocess

_EC = ["-newkey", "ec", "-pkeyopt", "ec_paramgen_curve:prime256v1", "-nodes"]


def _openssl(*args):
    subprocess.run(["openssl", *args], check=True, capture_output=True)


def make_ca(folder, name):
    """(NAME.crt, NAME.key) in `folder`: a self-signed CA."""
    cert, key = os.path.join(folder, f"{name}.crt"), os.path.join(folder, f"{name}.key")
    _openssl("req", "-x509", *_EC, "-days", "2", "-keyout", key, "-out", cert, "-subj", f"/CN={name}",
             "-addext", "basicConstraints=critical,CA:TRUE", "-addext", "keyUsage=critical,keyCertSign,cRLSign")
    return cert, key


def issue(folder, ca, name, server):
    """(NAME.crt, NAME.key) in `folder`, signed by `ca` (a make_ca pair), subject CN=NAME: a server
    certificate for localhost and 127.0.0.1, or (server False) a client certificate."""
    cert, key = os.path.join(folder, f"{name}.crt"), os.path.join(folder, f"{name}.key")
    csr, ext = os.path.join(folder, f"{name}.csr"), os.path.join(folder, f"{name}.ext")
    with open(ext, "w") as f:
        f.write("subjectAltName=DNS:localhost,IP:127.0.0.1\nextendedKeyUsage=serverAuth\n" if server
                else "extendedKeyUsage=clientAuth\n")
    _openssl("req", *_EC, "-keyout", key, "-out", csr, "-subj", f"/CN={name}")
    _openssl("x509", "-req", "-days", "2", "-in", csr, "-CA", ca[0], "-CAkey", ca[1], "-CAcreateserial",
             "-out", cert, "-extfile", ext)
    return cert, key

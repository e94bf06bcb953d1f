"""The keystore of a secure run (``uucv keys``, ``--secure DIR``), without zenoh.

One folder per run, in the spirit of SROS2's keystore: a certificate authority made for the
run, and one certificate and private key per process role, each naming the role in its
subject's common name (``uucv-world``, ``uucv-board``, ``uucv-router``, ``uucv-agent-3``,
``uucv-agents-0-4``).  The router's access-control policy (:func:`access_control`) gives each
common name the keys its role may put and subscribe to, derived from the mission: an agent's
certificate speaks for its own vehicles only.  The CA's private key is not kept: a keystore is
rotated by making a new one (docs/security.md).

Files: ``ca.pem`` (the CA's certificate), ``ROLE.pem`` and ``ROLE.key`` (0600) for each role,
and ``keystore.json`` (the format, the mission's name and number of vehicles, each role's
common name and vehicles, the router's addresses).
"""

from __future__ import annotations

import datetime
import ipaddress
import json
import os
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from uucv.runtime.bus import HOST_TOKEN_FROM
from uucv.runtime.spec import format_ids, parse_ids
from uucv_common.errors import UucvError
from uucv_common.files import write_text_atomic

#: Version of ``keystore.json``.
KEYSTORE_FORMAT = "uucv-keys/1"
KEYSTORE_FILE = "keystore.json"
CA_FILE = "ca.pem"
#: Where a router (or the world of ``uucv run``, which routes) may be reached by default.
DEFAULT_ADDRESSES = ("127.0.0.1", "localhost")
#: Validity of the certificates, days.
DEFAULT_DAYS = 365


class KeystoreError(UucvError):
    """A keystore that cannot be made or used (one line naming the file)."""


@dataclass(frozen=True)
class Role:
    """One certificate of the keystore.

    Attributes:
        name: the file stem and the role's name (``world``, ``board``, ``router``,
            ``agent-3``, ``agents-0-4``).
        vehicles: the vehicle ids an agent's certificate speaks for (empty otherwise).
    """

    name: str
    vehicles: tuple[int, ...] = ()

    @property
    def common_name(self) -> str:
        return f"uucv-{self.name}"

    @property
    def listens(self) -> bool:
        """Whether the role routes for others (its certificate names the addresses)."""
        return self.name in ("world", "router")


def agent_role(ids: Iterable[int]) -> Role:
    """The role of the agent process of vehicles ``ids`` (one vehicle or a host)."""
    ids = tuple(sorted(int(v) for v in ids))
    name = f"agent-{ids[0]}" if len(ids) == 1 else f"agents-{format_ids(ids)}"
    return Role(name.replace(",", "_"), ids)


def roles_for(n_vehicles: int, blocks: Sequence[np.ndarray] | None = None) -> list[Role]:
    """The world, the board, the router and one agent role per block of vehicle ids (None:
    one per vehicle)."""
    blocks = blocks if blocks is not None else [np.array([v]) for v in range(n_vehicles)]
    return [Role("world"), Role("board"), Role("router"), *(agent_role(b) for b in blocks)]


def parse_blocks(texts: Sequence[str], n_vehicles: int) -> list[np.ndarray] | None:
    """The ``--agents IDS`` blocks of ``uucv keys`` (None: one per vehicle), each a set of
    vehicles no other block has."""
    if not texts:
        return None
    blocks = [parse_ids(text, n_vehicles, flag="--agents") for text in texts]
    seen: set[int] = set()
    for block in blocks:
        twice = seen.intersection(block.tolist())
        if twice:
            raise KeystoreError(f"--agents: vehicle {min(twice)} is in two blocks")
        seen.update(block.tolist())
    return blocks


def _name(common_name: str) -> Any:
    from cryptography import x509
    from cryptography.x509.oid import NameOID

    return x509.Name([x509.NameAttribute(NameOID.ORGANIZATION_NAME, "uucv"),
                      x509.NameAttribute(NameOID.COMMON_NAME, common_name)])


def _alt_names(addresses: Iterable[str]) -> Any:
    from cryptography import x509

    names = []
    for address in addresses:
        try:
            names.append(x509.IPAddress(ipaddress.ip_address(address.strip("[]"))))
        except ValueError:
            names.append(x509.DNSName(address))
    return x509.SubjectAlternativeName(names)


def _certificate(subject: str, key: Any, issuer: str, issuer_key: Any, *, ca: bool,
                 addresses: Iterable[str], days: int) -> Any:
    from cryptography import x509
    from cryptography.hazmat.primitives import hashes
    from cryptography.x509.oid import ExtendedKeyUsageOID

    now = datetime.datetime.now(datetime.UTC)
    builder = (x509.CertificateBuilder().subject_name(_name(subject))
               .issuer_name(_name(issuer)).public_key(key.public_key())
               .serial_number(x509.random_serial_number())
               .not_valid_before(now - datetime.timedelta(minutes=5))
               .not_valid_after(now + datetime.timedelta(days=days))
               .add_extension(x509.BasicConstraints(ca=ca, path_length=None), critical=True))
    if ca:
        builder = builder.add_extension(x509.KeyUsage(
            digital_signature=True, key_cert_sign=True, crl_sign=True, content_commitment=False,
            key_encipherment=False, data_encipherment=False, key_agreement=False,
            encipher_only=False, decipher_only=False), critical=True)
    else:
        builder = (builder.add_extension(x509.KeyUsage(
            digital_signature=True, key_cert_sign=False, crl_sign=False,
            content_commitment=False, key_encipherment=False, data_encipherment=False,
            key_agreement=False, encipher_only=False, decipher_only=False), critical=True)
            .add_extension(x509.ExtendedKeyUsage([ExtendedKeyUsageOID.SERVER_AUTH,
                                                  ExtendedKeyUsageOID.CLIENT_AUTH]),
                           critical=False)
            .add_extension(_alt_names(addresses or [subject]), critical=False))
    return builder.sign(issuer_key, hashes.SHA256())


def _pem(cert: Any) -> str:
    from cryptography.hazmat.primitives import serialization

    return cert.public_bytes(serialization.Encoding.PEM).decode()


def _write_key(path: Path, key: Any) -> None:
    """The private key, PKCS#8 PEM, readable by its owner only (0600 from the start)."""
    from cryptography.hazmat.primitives import serialization

    data = key.private_bytes(serialization.Encoding.PEM, serialization.PrivateFormat.PKCS8,
                             serialization.NoEncryption())
    tmp = path.with_name(f".{path.name}.tmp")
    fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o600)
    try:
        os.fchmod(fd, 0o600)
        os.write(fd, data)
        os.fsync(fd)
    finally:
        os.close(fd)
    os.replace(tmp, path)


def keystore_files(roles: Iterable[Role]) -> tuple[str, ...]:
    """The names of the files a keystore of ``roles`` holds."""
    return (CA_FILE, KEYSTORE_FILE,
            *(f"{r.name}.{ext}" for r in roles for ext in ("pem", "key")))


def make_keystore(out: Path, *, mission_name: str, n_vehicles: int, roles: Sequence[Role],
                  addresses: Sequence[str] = DEFAULT_ADDRESSES, days: int = DEFAULT_DAYS
                  ) -> tuple[Path, ...]:
    """Write a keystore of ``roles`` into the folder ``out`` (created if missing); returns
    the files written.  ``addresses``: the IP addresses and host names the world's and the
    router's certificates are valid for (a process connecting to them checks it)."""
    from cryptography.hazmat.primitives.asymmetric import ec

    if days < 1:
        raise KeystoreError(f"--days: expected a number of days >= 1, got {days}")
    for address in addresses:
        _alt_names([address])  # a bad name fails here, before anything is written
    out = Path(out)
    try:
        out.mkdir(parents=True, exist_ok=True)
        os.chmod(out, 0o700)
    except OSError as exc:
        raise KeystoreError(f"--out: cannot create {out}: {exc.strerror or exc}") from None
    ca_key = ec.generate_private_key(ec.SECP256R1())
    ca_name = f"uucv CA of {mission_name}"
    ca = _certificate(ca_name, ca_key, ca_name, ca_key, ca=True, addresses=(), days=days)
    written = [write_text_atomic(out / CA_FILE, _pem(ca))]
    for role in roles:
        key = ec.generate_private_key(ec.SECP256R1())
        cert = _certificate(role.common_name, key, ca_name, ca_key, ca=False,
                            addresses=addresses if role.listens else (), days=days)
        _write_key(out / f"{role.name}.key", key)
        written += [out / f"{role.name}.key", write_text_atomic(out / f"{role.name}.pem",
                                                                _pem(cert))]
    doc = {"format": KEYSTORE_FORMAT, "mission": mission_name, "n_vehicles": n_vehicles,
           "addresses": list(addresses),
           "roles": {r.name: {"common_name": r.common_name,
                              "vehicles": format_ids(r.vehicles)} for r in roles}}
    written.append(write_text_atomic(out / KEYSTORE_FILE, json.dumps(doc, indent=2) + "\n"))
    return tuple(written)


@dataclass(frozen=True)
class Keystore:
    """A keystore folder as a process uses it."""

    folder: Path
    n_vehicles: int
    roles: tuple[Role, ...]

    @classmethod
    def open(cls, folder: str | Path, n_vehicles: int | None = None) -> Keystore:
        """The keystore in ``folder``; a missing or foreign one is a one-line error naming
        ``--secure`` and the file (and a mission with another number of vehicles)."""
        folder = Path(folder)
        path = folder / KEYSTORE_FILE
        try:
            doc = json.loads(path.read_text())
        except OSError as exc:
            raise KeystoreError(f"--secure: {path}: {exc.strerror or exc} (make one with "
                                "`uucv keys MISSION --out DIR`)") from None
        except ValueError:
            raise KeystoreError(f"--secure: {path}: not a keystore (not JSON)") from None
        if not isinstance(doc, dict) or doc.get("format") != KEYSTORE_FORMAT:
            raise KeystoreError(f"--secure: {path}: not a {KEYSTORE_FORMAT} keystore")
        count = doc.get("n_vehicles")
        if n_vehicles is not None and count != n_vehicles:
            raise KeystoreError(f"--secure: {path}: made for {count} vehicles, the mission has "
                                f"{n_vehicles}")
        try:
            roles = tuple(Role(name, tuple(parse_ids(spec["vehicles"], count).tolist())
                               if spec["vehicles"] else ())
                          for name, spec in doc["roles"].items())
        except (KeyError, TypeError, AttributeError, UucvError):
            raise KeystoreError(f"--secure: {path}: roles: not a keystore's roles") from None
        return cls(folder, int(count), roles)

    def role(self, name: str) -> Role:
        """The role ``name`` (``world``, ``board``, ``router``, or an agent's)."""
        for role in self.roles:
            if role.name == name:
                return role
        names = [r.name for r in self.roles]
        shown = ", ".join(names[:6]) + (f", ... ({len(names)} in all)" if len(names) > 6 else "")
        raise KeystoreError(f"--secure: {self.folder}: no certificate for {name} (it holds "
                            f"{shown}; uucv keys --agents makes one for an agent host)")

    def agent(self, ids: Iterable[int]) -> Role:
        """The role of the agent process of vehicles ``ids``: its certificate must speak
        for exactly these vehicles."""
        return self.role(agent_role(ids).name)

    def files(self, role: Role) -> tuple[Path, Path, Path]:
        """(CA certificate, the role's certificate, its private key), each checked present."""
        paths = (self.folder / CA_FILE, self.folder / f"{role.name}.pem",
                 self.folder / f"{role.name}.key")
        for path in paths:
            if not path.is_file():
                raise KeystoreError(f"--secure: {path}: file not found")
        return paths


# --- the router's access-control policy -----------------------------------------------------

#: Every run's keys: one router may serve several runs of one keystore.
_PREFIX = "uucv/*"


def _rule(rule_id: str, messages: list[str], keys: list[str], flows: list[str]) -> dict:
    return {"id": rule_id, "messages": messages, "flows": flows, "permission": "allow",
            "key_exprs": keys}


def _ids(vehicles: Iterable[int], key: str) -> list[str]:
    return [f"{_PREFIX}/{key}/{v}" for v in vehicles]


def role_rules(role: Role) -> dict[str, list[str]]:
    """What a role may send into the router (ingress), by message kind: the keys it may put,
    subscribe to, query, answer, and hold or watch liveliness tokens on (docs/protocol.md's
    table of keys; a token is ``alive/<who>/<zid>``, and a process asks whether its own
    participant's token is held already)."""
    p = _PREFIX
    if role.name == "world":
        return {"put": [f"{p}/clock"], "declare_queryable": [f"{p}/fields"],
                "reply": [f"{p}/fields"],
                "declare_subscriber": [f"{p}/state/*", f"{p}/command", f"{p}/event/*"],
                "liveliness_token": [f"{p}/alive/world/*"],
                "declare_liveliness_subscriber": [f"{p}/alive/**"],
                "liveliness_query": [f"{p}/alive/**"]}
    if role.name == "board":
        return {"put": [f"{p}/command"], "query": [f"{p}/fields"],
                "declare_subscriber": [f"{p}/clock", f"{p}/state/*"],
                "liveliness_token": [f"{p}/alive/board/*"],
                "declare_liveliness_subscriber": [f"{p}/alive/world/*"],
                "liveliness_query": [f"{p}/alive/world/*", f"{p}/alive/board/*"]}
    if role.vehicles:
        tokens = [f"{key}/*" for key in _ids(role.vehicles, "alive/vehicle")]
        # A host's one token, and the one it replaces it with once some of its vehicles
        # were dropped (alive/host/<ids>/<zid>/<carried>): its own ids only.
        host = ([f"{p}/alive/host/{format_ids(role.vehicles)}/*",
                 f"{p}/alive/host/{format_ids(role.vehicles)}/*/*"]
                if len(role.vehicles) >= HOST_TOKEN_FROM else [])
        return {"put": _ids(role.vehicles, "state") + _ids(role.vehicles, "event"),
                "query": [f"{p}/fields"],
                "declare_subscriber": [f"{p}/clock", f"{p}/command", f"{p}/state/*"],
                "liveliness_token": tokens + host,
                "declare_liveliness_subscriber": [f"{p}/alive/world/*", f"{p}/alive/board/*"],
                "liveliness_query": [f"{p}/alive/world/*", f"{p}/alive/board/*", *tokens,
                                     f"{p}/alive/host/**"]}
    return {}  # the router itself sends nothing of a run


#: What the router may pass on to any process of the keystore (egress): a process receives
#: only what it subscribed to, and its subscriptions are limited at ingress.
_EGRESS = ["put", "delete", "declare_subscriber", "query", "reply", "declare_queryable",
           "liveliness_token", "liveliness_query", "declare_liveliness_subscriber"]


def access_control(keystore: Keystore) -> dict[str, Any]:
    """The zenoh ``access_control`` section of the router of a secure run: deny by default;
    each certificate's common name may send only its role's messages (:func:`role_rules`),
    and receive whatever the router forwards under ``uucv/``."""
    rules = [_rule("egress", _EGRESS, [f"{_PREFIX}/**"], ["egress"])]
    subjects, policies = [], []
    for role in keystore.roles:
        subject = f"subject-{role.name}"
        subjects.append({"id": subject, "cert_common_names": [role.common_name]})
        ids = ["egress"]
        for i, (message, keys) in enumerate(role_rules(role).items()):
            rules.append(_rule(f"{role.name}-{i}", [message], keys, ["ingress"]))
            ids.append(f"{role.name}-{i}")
        policies.append({"id": f"policy-{role.name}", "rules": ids, "subjects": [subject]})
    return {"enabled": True, "default_permission": "deny", "rules": rules,
            "subjects": subjects, "policies": policies}


def tls_settings(keystore: Keystore, role: Role) -> dict[str, Any]:
    """The zenoh ``transport/link/tls`` settings of ``role``: the run's CA, mutual
    authentication, and the role's certificate and key on both sides (listening and
    connecting)."""
    ca, cert, key = (str(p.resolve()) for p in keystore.files(role))
    return {"root_ca_certificate": ca, "enable_mtls": True,
            "listen_certificate": cert, "listen_private_key": key,
            "connect_certificate": cert, "connect_private_key": key}


def rules_text(keystore: Keystore) -> str:
    """The access-control section as JSON (for a reader, and for ``zenohd``)."""
    return json.dumps(access_control(keystore), indent=2)

"""Fill a local Hugging Face hub cache from a folder, the way a download would leave it.

Tests use it to load hub repositories with ``HF_HUB_OFFLINE=1``: huggingface_hub resolves
``refs/<revision>`` to a snapshot folder and never touches the network.
"""

from __future__ import annotations

import hashlib
import shutil
from pathlib import Path


def fill_hub_cache(cache: Path, repo_id: str, folder: Path, revision: str = "main") -> Path:
    """Copy ``folder``'s files into ``cache`` as snapshot ``revision`` of model ``repo_id``.

    :return: the snapshot folder.
    """
    files = sorted(p for p in folder.iterdir() if p.is_file())
    digest = hashlib.sha1(b"".join(p.name.encode() + p.read_bytes() for p in files)).hexdigest()
    repo = cache / ("models--" + repo_id.replace("/", "--"))
    snapshot = repo / "snapshots" / digest
    snapshot.mkdir(parents=True, exist_ok=True)
    for path in files:
        shutil.copy(path, snapshot / path.name)
    (repo / "refs").mkdir(exist_ok=True)
    (repo / "refs" / revision).write_text(digest)
    return snapshot

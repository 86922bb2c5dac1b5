"""``--device``: the one check of a torch device flag, shared by every CLI."""

from __future__ import annotations

from harness.cli.errors import ConfigError, choice_error

#: ``--device`` values besides ``cuda:<index>``.
DEVICES = ("auto", "cpu", "cuda")


def check_device(flag: str, value: str) -> str:
    """Refuse a ``--device`` this machine cannot run on, before anything is built.

    SB3 silently trains on the CPU when asked for CUDA on a machine without it (its
    ``get_device``), so a run meant for a GPU would take days and say nothing; ``auto`` keeps
    SB3's choice (CUDA when present, else CPU).

    :param flag: the flag's name, for the message.
    :param value: ``auto``, ``cpu``, ``cuda`` or ``cuda:<index>``.
    :return: ``value``.
    :raises ConfigError: for another value, for CUDA where torch sees no CUDA device, or for an
        index beyond the devices present.
    """
    import torch

    kind, _, index = value.partition(":")
    if kind not in DEVICES or (index and (kind != "cuda" or not index.isdigit())):
        raise choice_error(flag, value, (*DEVICES, "cuda:<index>"))
    if kind != "cuda":
        return value
    if not torch.cuda.is_available():
        why = "torch was built without CUDA" if torch.version.cuda is None else "no CUDA device is visible"
        raise ConfigError(f"{flag} {value}: CUDA is not available here ({why}, torch {torch.__version__}); "
                          "use --device cpu, or auto to take a GPU when there is one")  # fmt: skip
    count = torch.cuda.device_count()
    if index and int(index) >= count:
        raise ConfigError(f"{flag} {value}: this machine has {count} CUDA device(s), cuda:0 to cuda:{count - 1}")
    return value

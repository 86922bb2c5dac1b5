"""DrQ-v2's random-shift image augmentation, on a whole batch at once.

As the reference ``RandomShiftsAug`` (facebookresearch/drqv2 ``drqv2.py``): replicate-pad by
``pad`` pixels, pick an integer shift in ``[0, 2 * pad]`` per sample and axis, and read the
shifted image with bilinear ``grid_sample``. The sampling grid lands exactly on pixel centres,
so the result is the shifted crop of the padded image up to float rounding. Unlike the reference,
non-square images are allowed (x and y use their own sizes); for square images the grid and the
random draws are the reference's.

``mode="crop"`` computes that crop directly: one gather from the unpadded image with clamped
indices (replicate padding), on the stored dtype, so uint8 batches stay uint8 until the encoder.
It draws the same shifts from the same random numbers and differs from ``grid_sample`` only by
the latter's rounding (under 0.004 on the 0-255 scale); on CPU it was 7-10x faster.
"""

from __future__ import annotations

import torch as th
from torch import nn
from torch.nn import functional

from drqv2.errors import DrQV2ConfigError, check_int, did_you_mean

#: How the shift is applied: the reference's bilinear ``grid_sample``, or the exact integer crop.
AUGMENTATION_MODES = ("grid_sample", "crop")


def check_mode(mode: object) -> str:
    """Validate an augmentation mode.

    :raises DrQV2ConfigError: naming the value and the allowed ones.
    """
    if mode not in AUGMENTATION_MODES:
        hint = did_you_mean(str(mode), AUGMENTATION_MODES)
        raise DrQV2ConfigError(f"augmentation_mode must be one of {list(AUGMENTATION_MODES)}, got {mode!r}.{hint}")
    return str(mode)


def check_pad(pad: object) -> int:
    """Validate an augmentation pad (an integer >= 0).

    :raises DrQV2ConfigError: naming the value.
    """
    return check_int("augmentation_pad", pad, 0)


class RandomShiftsAug(nn.Module):
    """Random integer shifts of up to ``pad`` pixels, drawn independently per sample.

    :param pad: the padding (and largest shift) in pixels; 0 returns the input unchanged up to
        float rounding (the grid still runs, so a misplaced grid would show).
    :param mode: ``grid_sample`` (the reference) or ``crop`` (the same shifts, computed exactly).
    """

    def __init__(self, pad: int = 4, mode: str = "grid_sample") -> None:
        super().__init__()
        self.pad = check_pad(pad)
        self.mode = check_mode(mode)

    def forward(self, x: th.Tensor) -> th.Tensor:
        """Shift an ``(N, C, H, W)`` batch on the 0-255 scale (normalisation comes after).

        :param x: the batch. ``grid_sample`` works in float (uint8 input is converted);
            ``crop`` keeps the input's dtype.
        :return: a tensor of the same shape (float for ``grid_sample``).
        """
        if x.dim() != 4:
            raise TypeError(f"RandomShiftsAug needs an (N, C, H, W) tensor, got shape {tuple(x.shape)}")
        n, _, h, w = x.shape
        pad = self.pad
        # Both modes draw the shifts with this one call, as the reference does (same random stream).
        shift = th.randint(0, 2 * pad + 1, size=(n, 1, 1, 2), device=x.device, dtype=th.float32)
        if self.mode == "crop":
            return self._crop(x, shift.long())
        x = x if x.is_floating_point() else x.float()
        shift = shift.to(x.dtype)
        if pad > 0:
            x = functional.pad(x, (pad, pad, pad, pad), mode="replicate")
        padded_h, padded_w = h + 2 * pad, w + 2 * pad
        # linspace(-1 + eps, 1 - eps, size)[:n] with eps = 1 / size puts sample i on the centre of
        # padded pixel i (align_corners=False), so a shift of s * 2 / size moves by s whole pixels.
        eps_w, eps_h = 1.0 / padded_w, 1.0 / padded_h
        xs = th.linspace(-1.0 + eps_w, 1.0 - eps_w, padded_w, device=x.device, dtype=x.dtype)[:w]
        ys = th.linspace(-1.0 + eps_h, 1.0 - eps_h, padded_h, device=x.device, dtype=x.dtype)[:h]
        # (1, h, w, 2): grid[..., 0] is x (width), grid[..., 1] is y (height).
        base_grid = th.stack([xs.unsqueeze(0).expand(h, w), ys.unsqueeze(1).expand(h, w)], dim=2)[None]
        scale = th.tensor([2.0 / padded_w, 2.0 / padded_h], device=x.device, dtype=x.dtype)
        grid = base_grid + shift * scale
        return functional.grid_sample(x, grid, padding_mode="zeros", align_corners=False)

    def _crop(self, x: th.Tensor, shift: th.Tensor) -> th.Tensor:
        # Output pixel (i, j) of sample b is padded pixel (i + sy, j + sx), i.e. original pixel
        # (i + sy - pad, j + sx - pad) clamped into the image: replicate padding without padding.
        n, c, h, w = x.shape
        sx, sy = shift[:, 0, 0, 0], shift[:, 0, 0, 1]
        rows = (sy[:, None] + th.arange(h, device=x.device) - self.pad).clamp_(0, h - 1)
        cols = (sx[:, None] + th.arange(w, device=x.device) - self.pad).clamp_(0, w - 1)
        index = (rows[:, :, None] * w + cols[:, None, :]).view(n, 1, h * w).expand(n, c, h * w)
        return x.reshape(n, c, h * w).gather(2, index).view(n, c, h, w)

"""Draw the next replay batch on a background thread while the current update runs.

Sampling a 256 x 9 x 84 x 84 batch from :class:`~drqv2.buffers.FrameStackReplayBuffer` gathers
2 x 16 MB of frames: a few ms on CPU, next to an update of a few ms on a GPU. The reference
hides it behind its DataLoader workers; :class:`BatchPrefetcher` does it with one thread, since
numpy's gathers and torch's kernels release the GIL.

What changes, declared (``prefetch: true``, off by default):

- the batch of update ``k + 1`` is drawn while update ``k`` runs. Within one ``train`` call no
  transition is added in between, so those batches are the ones sampling in turn would give
  (the draw uses numpy's global generator, which the update does not touch). The first batch of
  each ``train`` call was drawn at the end of the previous call, before the env steps of the
  rollout in between, so it never contains their ``train_freq`` newest transitions;
- the buffer is only read while the update runs: :meth:`BatchPrefetcher.wait` returns once the
  draw is done, so ``add`` never races a gather.

Exact resume: the indices of the waiting batch are what a checkpoint must keep (the buffer
is saved at the same instant, so gathering them again gives the same batch); the algorithm
saves them with the model and hands them back through :meth:`BatchPrefetcher.take`.
"""

from __future__ import annotations

from concurrent.futures import Future, ThreadPoolExecutor

import numpy as np
from stable_baselines3.common.type_aliases import ReplayBufferSamples
from stable_baselines3.common.vec_env import VecNormalize

from drqv2.buffers import FrameStackReplayBuffer

Batch = tuple[np.ndarray, ReplayBufferSamples]


class BatchPrefetcher:
    """One background draw ahead of the updates of a :class:`FrameStackReplayBuffer`.

    :param buffer: the replay to draw from.
    """

    def __init__(self, buffer: FrameStackReplayBuffer) -> None:
        self.buffer = buffer
        self._executor: ThreadPoolExecutor | None = None
        self._future: Future[Batch] | None = None
        self._ready: Batch | None = None

    def _draw(self, batch_size: int, env: VecNormalize | None) -> Batch:
        indices = self.buffer.sample_indices(batch_size)
        return indices, self.buffer._get_samples(indices, env=env)

    def start(self, batch_size: int, env: VecNormalize | None = None) -> None:
        """Begin drawing the next batch in the background (one at most is ever pending)."""
        self.wait()
        if self._executor is None:
            self._executor = ThreadPoolExecutor(max_workers=1, thread_name_prefix="drqv2-prefetch")
        self._future = self._executor.submit(self._draw, batch_size, env)

    def wait(self) -> np.ndarray | None:
        """Finish the pending draw, if any; the indices of the batch now waiting (``None``: none).

        :raises ValueError: what the draw raised (e.g. no transition can be sampled yet).
        """
        if self._future is not None:
            future, self._future = self._future, None
            self._ready = future.result()
        return None if self._ready is None else self._ready[0]

    def take(
        self, batch_size: int, env: VecNormalize | None = None, saved: np.ndarray | None = None
    ) -> ReplayBufferSamples:
        """The batch for this update: the one drawn ahead, else ``saved`` gathered again, else a new draw.

        :param batch_size: the transitions per batch; a waiting batch of another size is dropped.
        :param env: a ``VecNormalize`` to normalise with, if any.
        :param saved: indices a loaded model kept from before its save (see the module docstring);
            used only when they are all still valid transitions of ``buffer``.
        """
        self.wait()
        ready, self._ready = self._ready, None
        if ready is not None and len(ready[0]) == batch_size:
            return ready[1]
        if saved is not None and len(saved) == batch_size and self.buffer.is_valid(saved).all():
            return self.buffer._get_samples(np.asarray(saved, dtype=np.int64), env=env)
        return self._draw(batch_size, env)[1]

    def close(self) -> None:
        """Drop any waiting batch and stop the thread."""
        self._future = self._ready = None
        if self._executor is not None:
            self._executor.shutdown(wait=True)
            self._executor = None

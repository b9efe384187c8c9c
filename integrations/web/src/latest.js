// Latest-wins requests: at most one request in flight; edits made meanwhile collapse into one
// follow-up request with the newest value, and a reply never overwrites the result of a newer one.
export function createLatestWins(send, { onResult, onError, onIdle } = {}) {
  let inFlight = false;
  let pending = null;         // { value, seq } waiting for the in-flight request
  let nextSeq = 0;
  let appliedSeq = -1;
  const idleWaiters = [];

  async function run(job) {
    inFlight = true;
    try {
      const result = await send(job.value);
      if (job.seq > appliedSeq) {
        appliedSeq = job.seq;
        onResult?.(result, job.value);
      }
    } catch (err) {
      if (job.seq > appliedSeq) {
        appliedSeq = job.seq;
        onError?.(err, job.value);
      }
    }
    inFlight = false;
    if (pending) {
      const next = pending;
      pending = null;
      run(next);
    } else {
      onIdle?.();
      while (idleWaiters.length) idleWaiters.shift()();
    }
  }

  return {
    submit(value) {
      const job = { value, seq: nextSeq++ };
      if (inFlight) pending = job;
      else run(job);
    },
    busy: () => inFlight || pending !== null,
    // Resolves once nothing is in flight or waiting.
    idle() {
      if (!inFlight && !pending) return Promise.resolve();
      return new Promise((resolve) => idleWaiters.push(resolve));
    },
  };
}

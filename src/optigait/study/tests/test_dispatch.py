"""study.runner._dispatch: a task goes to the workers only when its guesses are solved and a
worker is free; of the ready ones, the one most others wait for, then the plan's order."""

import time

from optigait.study.config import config_from_dict
from optigait.study.runner import _dispatch
from optigait.study.tasks import plan, priorities


def _run(task, *deps):
    time.sleep(0.02)
    return {"task": task.key}


def test_one_task_per_free_worker_in_priority_order():
    from distributed import Client

    tasks = plan(config_from_dict({}))
    submitted, reported = [], []
    in_flight_at_submit = []
    with Client(processes=False, n_workers=1, threads_per_worker=2, dashboard_address=None) as client:
        def submit(task, *deps):
            in_flight_at_submit.append(len(submitted) - len(reported))
            submitted.append(task.key)
            return client.submit(_run, task, *deps, key=f"t-{task.id}-{time.time_ns()}", pure=False)

        _dispatch(client, tasks, priorities(tasks), submit, lambda task, meta: reported.append(meta["task"]))
    assert sorted(reported) == sorted(t.key for t in tasks)
    assert max(in_flight_at_submit) < 2  # never more tasks out than the two threads
    # tracking alone, then J2 from it (the guess of seven) beside the plan's first other task
    assert submitted[:3] == ["baseline/tracking", "baseline/J2-from-tracking", "baseline/J1-from-tracking"]
    for t in tasks:  # nothing starts before what it starts from has finished
        for dep in t.dependency_keys:
            assert reported.index(dep) < submitted.index(t.key)

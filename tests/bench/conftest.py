"""Helpers of the bench-import tests: a test of the example plan with a recording."""

import pytest

from campaign.plan.schema import Channel, Recording


@pytest.fixture
def with_recording(example_plan):
    """``with_recording(number, file, channels, **changes)``: test #number of the example plan
    with a recording (``channels``: signal -> (name, unit) or Channel) and other changes."""

    def make(number, file, channels, recording=None, **changes):
        chans = {
            s: c if isinstance(c, Channel) else Channel(name=c[0], unit=c[1])
            for s, c in channels.items()
        }
        rec = Recording(file=str(file), channels=chans, **(recording or {}))
        return example_plan.test(number).model_copy(update={"recording": rec, **changes})

    return make

"""The one unit-quaternion check that the scene loader, the arm check and the command line share."""

import numpy as np
import pytest

from sds_ompl.geometry.transforms import check_unit_quaternion, quaternion_to_matrix


@pytest.mark.parametrize("quaternion", [[1, 0, 0, 0], [0.5, 0.5, 0.5, 0.5], [0, 0, 0, 1 + 5e-7]])
def test_unit_quaternions_pass_normalised(quaternion):
    checked = check_unit_quaternion(quaternion)
    assert np.linalg.norm(checked) == pytest.approx(1.0, abs=1e-15)
    assert np.allclose(checked, np.asarray(quaternion) / np.linalg.norm(quaternion))


@pytest.mark.parametrize(("quaternion", "message"), [
    ([0, 2, 0, 0], "its norm is 2"),
    ([0.5, 0.5, 0.5, 0.49], "its norm is 0.995"),
    ([1, 0, 0], "four finite numbers"),
    ([1, 0, 0, np.nan], "four finite numbers"),
])
def test_other_quaternions_are_refused_with_the_reason(quaternion, message):
    with pytest.raises(ValueError, match=message):
        check_unit_quaternion(quaternion)


def test_a_quarter_turn_about_z():
    half = np.sqrt(0.5)
    rotation = quaternion_to_matrix(check_unit_quaternion([half, 0, 0, half]))
    assert np.allclose(rotation @ [1.0, 0.0, 0.0], [0.0, 1.0, 0.0])

"""Every file of the fuzz corpus (native/fuzz/corpus: hand-written malformed and invalid MEDIT
files, and the small inputs libFuzzer found reaching new code) through the real, uninstrumented
fcm-tet: a mesh or a typed refusal (geometry, parameter/file, limit), never a crash or an
internal error. The fuzz target checks the same in-process with ASan/UBSan (native/fuzz)."""
import pytest

from conftest import REPOSITORY
from freecad_mesher.core.errors import InvalidGeometryError, InvalidParameterError, MeshingLimitError
from freecad_mesher.core.native_runner import run_mesher

CORPUS = REPOSITORY / "native" / "fuzz" / "corpus"
# Coarse and capped, so the valid files among them mesh in a blink.
QUICK = ["--max-size", "1000", "--max-vertices", "2000"]

@pytest.mark.filterwarnings("error::pytest.PytestUnhandledThreadExceptionWarning")
@pytest.mark.parametrize("path", [pytest.param(p, id=str(p.relative_to(CORPUS))) for p in sorted(CORPUS.rglob("*")) if p.is_file()])
def test_a_corpus_file_is_meshed_or_refused_with_a_typed_error(tmp_path, path):
    try:
        run_mesher([path, tmp_path / "output.mesh", *QUICK], time_limit_s=60)
    except (InvalidGeometryError, InvalidParameterError, MeshingLimitError) as error:
        assert str(error).strip()  # a message for the user, not an empty refusal

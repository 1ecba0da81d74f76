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

# fcm-tet echoes a bad section name byte for byte into its ERROR line; these files put bytes that
# are not UTF-8 there, and the runner's stderr reader thread dies on them (UnicodeDecodeError), so
# the message is lost ("refused the input (exit 3)") and stderr is no longer drained.
NOT_UTF8_ERROR_LINE = {
    "section_name_not_utf8.mesh",  # the hand-written one: bytes E9 FF FE inside 'Vertices'
    "found/2bd90683414349e1e177894cd1a0619cb597fbc7",
    "found/744e7d573f7e8881e9da1face0724545e55d1295",
    "found/8c1e6ab4270792c51304ea06f47dc20ce51ba57b",
    "found/a496d3e71b3fe54c62d4a266f4833b039b14e36e",
    "found/a4efbdc8f2346591fd22552958ed3204b39227cb",
    "found/a816193c26c03819a3ac61d960cc245a4e02c6e7",
    "found/c09ef42be25f5df88e0e59869d2739dbf5f7e1cf",
    "found/e4ed3f405f7e98e3af4608d0a600e2d4cd78ff2e",
}


def corpus_file(path):
    name = str(path.relative_to(CORPUS))
    marks = [pytest.mark.xfail(strict=True, reason=(
        "core/native_runner.py decodes the mesher's output as strict UTF-8 (Popen text=True); "
        "errors='replace' there, and escaping in native/src/medit_io.cpp's messages, would fix it"))
    ] if name in NOT_UTF8_ERROR_LINE else []
    return pytest.param(path, id=name, marks=marks)


@pytest.mark.filterwarnings("error::pytest.PytestUnhandledThreadExceptionWarning")
@pytest.mark.parametrize("path", [corpus_file(p) for p in sorted(CORPUS.rglob("*")) if p.is_file()])
def test_a_corpus_file_is_meshed_or_refused_with_a_typed_error(tmp_path, path):
    try:
        run_mesher([path, tmp_path / "output.mesh", *QUICK], time_limit_s=60)
    except (InvalidGeometryError, InvalidParameterError, MeshingLimitError) as error:
        assert str(error).strip()  # a message for the user, not an empty refusal

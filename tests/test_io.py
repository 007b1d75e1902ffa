"""musclelab.io: two-column text files (AnyBody's exchange format)."""

import errno
import os
import re
import threading

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

import musclelab as ml
from musclelab import io as mlio


def write(tmp_path, text, name="data.txt", mode="w"):
    path = tmp_path / name
    if mode == "wb":
        path.write_bytes(text)
    else:
        path.write_text(text)
    return path


# --- good files ---------------------------------------------------------------------------


@pytest.mark.parametrize(
    "text",
    [
        "0 0.1\n0.5 0.2\n1 0.3\n",  # spaces
        "0\t0.1\n0.5\t0.2\n1\t0.3\n",  # tabs
        "  0   0.1  \n0.5 0.2\n   1 0.3",  # ragged whitespace, no final newline
        "0,0.1\n0.5,0.2\n1,0.3\n",  # comma
        "0, 0.1\n0.5 , 0.2\n1 ,0.3,\n",  # comma with spaces, one trailing comma
        "0;0.1\n0.5;0.2\n1;0.3\n",  # semicolon
        "t [s], activation\n0, 0.1\n0.5, 0.2\n1, 0.3\n",  # header row
        "time value\nTime Activity\n0 0.1\n0.5 0.2\n1 0.3\n",  # two header rows
        "# exported from AnyBody\n# t phi\n0 0.1\n\n0.5 0.2  # halfway\n\n1 0.3\n",  # comments
        "0 0.1\r\n0.5 0.2\r\n1 0.3\r\n",  # Windows line ends
        "\ufefft,phi\n0,0.1\n0.5,0.2\n1,0.3\n",  # UTF-8 byte order mark
        "0.0e0 1e-1\n5E-1 2.0e-1\n+1 .3\n",  # number spellings
    ],
)
def test_read_two_column_good(tmp_path, text):
    t, y = mlio.read_two_column(write(tmp_path, text))
    np.testing.assert_allclose(t, [0.0, 0.5, 1.0])
    np.testing.assert_allclose(y, [0.1, 0.2, 0.3])
    assert t.dtype == float and y.dtype == float


def test_read_two_column_accepts_str_path_and_latin1_header(tmp_path):
    path = write(tmp_path, "angle [\xb0], value\n0 1\n1 2\n".encode("latin-1"), mode="wb")
    t, y = mlio.read_two_column(str(path))
    assert list(t) == [0.0, 1.0] and list(y) == [1.0, 2.0]


def test_negative_values_and_times_are_numbers(tmp_path):
    t, y = mlio.read_two_column(write(tmp_path, "-0.1 -5\n0 -2.5\n"))
    assert list(t) == [-0.1, 0.0] and list(y) == [-5.0, -2.5]


# --- bad files: every error names the file and the line ----------------------------------


@pytest.mark.parametrize(
    "text, line, words",
    [
        ("0 0.1\n0.5 0.2 0.7\n1 0.3\n", 2, "expected 2 columns"),
        ("0 0.1\n0.5\n1 0.3\n", 2, "found 1"),
        ("0,0.1\n0.5,,0.2\n", 2, "found 3"),
        ("# c\n0 0.1\n0.5 abc\n", 3, "'abc' is not a number"),
        ("0 0.1\n0.5 1_0\n", 2, "'1_0' is not a number"),
        ("0 0.1\n,0.2\n", 2, "an empty field is not a number"),
        ("0 0.1\n0.5 nan\n1 0.3\n", 2, "finite"),
        ("0 0.1\ninf 0.2\n", 2, "finite"),
        ("0 0.1\n0.5 0.2\nEND\n", 3, "header lines must come before the data"),
        ("0 0.1\n0.5 0.2\n0.3 0.4\n", 3, "strictly increasing"),
        ("0 0.1\n0.5 0.2\n0.5 0.4\n", 3, "strictly increasing"),
        ("t phi\n\n0.5 0.2\n", 3, "at least 2 data rows"),
    ],
)
def test_read_two_column_bad(tmp_path, text, line, words):
    path = write(tmp_path, text, name="bad_input.txt")
    with pytest.raises(ValueError) as info:
        mlio.read_two_column(path)
    message = str(info.value)
    assert message.startswith(str(path))
    assert re.search(rf"\bline {line}\b", message), message
    assert words in message
    assert "\n" not in message


def test_unsorted_names_both_lines(tmp_path):
    path = write(tmp_path, "# header\n0 0\n\n0.5 1\n0.3 1\n")
    with pytest.raises(ValueError, match=r"line 5: time 0.3 s does not come after 0.5 s on line 4"):
        mlio.read_two_column(path)


def test_empty_and_header_only_files(tmp_path):
    for text in ["", "\n\n", "# only a comment\n", "time, value\n"]:
        path = write(tmp_path, text)
        with pytest.raises(ValueError, match=r"needs at least 2 data rows .*found 0 \(none in"):
            mlio.read_two_column(path)


def test_binary_file(tmp_path):
    path = write(tmp_path, b"\x00\x01\x02binary", name="x.bin", mode="wb")
    with pytest.raises(ValueError, match=r"x\.bin: not a text file"):
        mlio.read_two_column(path)


# --- paths the system refuses, and arguments that are not paths (finding 5) -----------------


@pytest.mark.parametrize("reader", [mlio.read_two_column, mlio.read_activation, mlio.read_length])
def test_a_missing_file_is_a_value_error_naming_it_and_what_to_do(tmp_path, reader):
    path = tmp_path / "nope.txt"
    with pytest.raises(ValueError, match=rf"^{re.escape(str(path))}: cannot read the .* file: "
                                         r"no such file; check the name and the folder") as info:
        reader(path)
    # also an OSError that carries the system's errno and the path (except OSError still works)
    assert isinstance(info.value, OSError) and isinstance(info.value, mlio.FileAccessError)
    assert info.value.errno == errno.ENOENT and info.value.filename == str(path)


def test_a_folder_or_a_path_through_a_file_is_refused_in_words(tmp_path):
    with pytest.raises(mlio.FileAccessError, match=r"is a folder, not a file; give the path "
                                                   r"of the activation file in it"):
        mlio.read_activation(tmp_path)
    inside_a_file = write(tmp_path, "0 0\n1 1\n", name="act.txt") / "sub.txt"
    with pytest.raises(mlio.FileAccessError, match=rf"{re.escape(str(tmp_path / 'act.txt'))} "
                                                   r"is a file, not a folder"):
        mlio.read_length(inside_a_file)


def test_an_empty_path_is_refused_in_words():
    with pytest.raises(ValueError, match=r"^activation file: the path is empty; give the "
                                         r"path of the file"):
        mlio.read_activation("")


@pytest.mark.skipif(not hasattr(os, "mkfifo"), reason="no named pipes on this system")
def test_a_pipe_is_not_read(tmp_path):
    """A named pipe (like read_activation(0), standard input) is not a file: it is refused
    before it is opened. A writer is waiting on it: read, it would give a valid profile."""
    fifo = tmp_path / "fifo"
    os.mkfifo(fifo)

    def feed():
        with open(fifo, "w") as pipe:  # blocks until the pipe is opened for reading
            pipe.write("0 0\n1 1\n")

    writer = threading.Thread(target=feed, daemon=True)
    writer.start()
    try:
        with pytest.raises(ValueError, match=r"fifo: cannot read the activation file: it is "
                                             r"not a regular file \(a pipe, device or socket\)"):
            mlio.read_activation(fifo)
    finally:  # let the writer finish: open the pipe for reading until it has written
        reader = os.open(fifo, os.O_RDONLY | os.O_NONBLOCK)
        writer.join()
        os.close(reader)


NOT_PATHS = [0, 1, True, False, None, 3.5, b"act.txt", ["act.txt"], object()]


@pytest.mark.parametrize("reader", [mlio.read_two_column, mlio.read_activation, mlio.read_length])
@pytest.mark.parametrize("value", NOT_PATHS, ids=repr)
def test_a_reader_refuses_what_is_not_a_path(reader, value):
    """Finding 6: an int was taken as a file descriptor (0 read standard input)."""
    with pytest.raises(ValueError, match=r"file must be a path \(a str or pathlib\.Path\), "
                                         rf"got {re.escape(repr(value))}"):
        reader(value)


NON_PATHS = st.one_of(st.integers(), st.booleans(), st.none(), st.floats(), st.binary(),
                     st.lists(st.text(max_size=5), max_size=2),
                     st.dictionaries(st.text(), st.none()))


@given(value=NON_PATHS)
def test_no_reader_takes_a_value_that_is_not_a_path(value):
    for reader in (mlio.read_two_column, mlio.read_activation, mlio.read_length):
        with pytest.raises(ValueError, match=r"file must be a path \(a str or pathlib\.Path\), "
                                             r"got "):
            reader(value)


@given(name=st.text(st.characters(blacklist_characters="/\x00", blacklist_categories=("Cs",)),
                    min_size=1, max_size=300))
def test_any_name_in_an_empty_folder_is_refused_in_words_naming_it(tmp_path_factory, name):
    """Missing, ".", "..", too long for the system: always a FileAccessError naming the path."""
    folder = tmp_path_factory.getbasetemp() / "an-empty-folder"
    folder.mkdir(exist_ok=True)
    path = str(folder / name)
    with pytest.raises(mlio.FileAccessError, match=rf"^{re.escape(path)}: cannot read the "
                                                   r"activation file: "):
        mlio.read_activation(path)


@pytest.mark.parametrize("parse", [mlio.parse_two_column, mlio.parse_activation])
def test_parsers_refuse_what_is_not_bytes(parse):
    with pytest.raises(ValueError, match=r"the contents of upload\.txt must be bytes, got str; "
                                         r"encode the text"):
        parse("0 0\n1 1\n", "upload.txt")
    with pytest.raises(ValueError, match=r"name must be the file's name \(a str\), got 7"):
        parse(b"0 0\n1 1\n", 7)


def test_column_names_in_messages(tmp_path):
    path = write(tmp_path, "0 0.1\n1 x\n")
    with pytest.raises(ValueError, match=r"column 2: 'x' is not a number \(activation\)"):
        mlio.read_activation(path)


# --- profiles -----------------------------------------------------------------------------


def test_read_activation_is_the_sampled_profile(tmp_path):
    t = np.array([0.0, 0.1, 0.2, 0.4, 1.0])
    phi = np.array([0.0, 0.0, 0.8, 1.0, 1.0])
    path = write(tmp_path, "".join(f"{a} {b}\n" for a, b in zip(t, phi, strict=True)))
    prof = mlio.read_activation(path)
    ref = ml.sampled_activation(t, phi)
    tt = np.linspace(-0.5, 1.5, 401)
    np.testing.assert_allclose(prof(tt), ref(tt))
    assert prof.final == 1.0
    assert prof.scalar(0.3) == pytest.approx(float(ref(np.array([0.3]))[0]))
    np.testing.assert_allclose(prof(t), phi)  # interpolates the samples


def test_read_activation_pchip_does_not_overshoot(tmp_path):
    # a sharp rise: a cubic spline would overshoot above 1 and below 0, PCHIP does not
    path = write(tmp_path, "0 0\n0.1 0\n0.15 1\n0.3 1\n0.5 1\n")
    prof = mlio.read_activation(path)
    y = prof(np.linspace(0.0, 0.5, 2001))
    assert y.min() >= 0.0 and y.max() <= 1.0
    assert np.all(np.diff(y) >= -1e-15)  # monotone data, monotone interpolant


def test_read_activation_refuses_values_outside_the_unit_interval(tmp_path):
    path = write(tmp_path, "t,activity\n0,0.2\n0.5,0.5\n1,1.3\n2,1.1\n", name="act.csv")
    with pytest.raises(ValueError, match=r"act\.csv, line 4: activation 1\.3 is outside "
                                         r"\[0, 1\] \(and 1 more\); clip it"):
        mlio.read_activation(path)


def test_read_activation_clips_to_unit_interval_when_asked(tmp_path):
    # AnyBody's muscle activity exceeds 1 when the muscle is too weak; the model then works at
    # full activation
    path = write(tmp_path, "t,activity\n0,-0.2\n0.5,0.5\n1,1.3\n")
    prof = mlio.read_activation(path, clip=True)
    assert prof.clipped_samples == 2
    assert prof.scalar(0.0) == 0.0
    assert prof.scalar(1.0) == 1.0
    assert prof.scalar(2.0) == 1.0  # held after the last sample
    assert prof.final == 1.0
    y = prof(np.linspace(-1.0, 2.0, 301))
    assert y.min() == 0.0 and y.max() == 1.0


def test_read_activation_drives_a_simulation(tmp_path):
    path = write(tmp_path, "0 1\n1 1\n")
    res = ml.simulate(ml.Isometric(0.423, 0.048, activation=mlio.read_activation(path)),
                      ml.soleus())
    assert round(float(res.tendon_force[-1])) == 1434


def test_read_length(tmp_path):
    path = write(tmp_path, "# t [s], L [m]\n0 0.415\n0.5 0.405\n1 0.405\n")
    prof = mlio.read_length(path)
    assert prof.scalar(0.0) == pytest.approx(0.415)
    assert prof.scalar(5.0) == pytest.approx(0.405)
    assert prof.final == pytest.approx(0.405)
    v = prof.derivative(np.array([0.25]))[0]
    assert v < 0.0


def test_read_length_rejects_non_positive_lengths(tmp_path):
    path = write(tmp_path, "0 0.415\n0.5 0\n", name="len.txt")
    with pytest.raises(ValueError, match=r"len\.txt, line 2: total length 0 m must be > 0 m"):
        mlio.read_length(path)


# --- writing ------------------------------------------------------------------------------


def test_write_two_column_round_trip(tmp_path):
    res = ml.simulate(ml.Isometric(0.423, 0.048), ml.soleus(), duration=0.5, samples=51)
    path = tmp_path / "force.txt"
    mlio.write_two_column(res, path, "tendon_force")
    t, F = mlio.read_two_column(path)
    np.testing.assert_allclose(t, res.t)
    np.testing.assert_allclose(F, res.tendon_force, rtol=1e-9)
    with pytest.raises(ValueError, match="quantity must be one of"):
        mlio.write_two_column(res, path, "nonsense")


def test_write_anybody_writes_its_two_input_files(tmp_path):
    res = ml.simulate(ml.Generic(ml.exponential_length(0.415, 0.405)), ml.soleus(),
                      duration=0.5, samples=51)
    written = mlio.write_anybody(res, tmp_path / "anybody")
    assert sorted(p.name for p in written.values()) == ["timeforce.txt", "timepos.txt"]
    for name, column in (("timepos.txt", "total_length"), ("timeforce.txt", "tendon_force")):
        lines = (tmp_path / "anybody" / name).read_text().splitlines()
        assert len(lines) == 51 and all(len(line.split()) == 2 for line in lines)  # no header
        t, y = mlio.read_two_column(tmp_path / "anybody" / name)
        np.testing.assert_allclose(t, res.t)
        np.testing.assert_allclose(y, getattr(res, column), rtol=1e-9)


def test_files_over_the_size_limits_are_refused_in_words(tmp_path, monkeypatch):
    path = write(tmp_path, "".join(f"{i} 0.5\n" for i in range(60)), name="big.txt")
    monkeypatch.setattr(mlio, "MAX_FILE_BYTES", 100)
    with pytest.raises(ValueError, match=r"big\.txt: the file has \d+ bytes; at most 100"):
        mlio.read_activation(path)
    monkeypatch.setattr(mlio, "MAX_FILE_BYTES", 10_000_000)
    monkeypatch.setattr(mlio, "MAX_KNOTS", 50)
    with pytest.raises(ValueError, match=r"big\.txt, line 51: more than 50 data rows"):
        mlio.read_activation(path)


def test_uploaded_contents_are_parsed_like_a_file():
    prof = mlio.parse_activation(b"t phi\n0 0\n0.1 1\n", "upload.txt")
    assert prof.scalar(0.1) == 1.0
    with pytest.raises(ValueError, match=r"upload\.txt, line 3, column 2: .__import__\(.* is "
                                         r"not a number"):
        mlio.parse_activation(b"0 0\n0.1 1\n0.2 __import__('os')\n", "upload.txt")


def test_write_csv(tmp_path):
    res = ml.simulate(ml.Isotonic(1300.0, 0.025), ml.soleus(), duration=0.2, samples=21)
    path = tmp_path / "r.csv"
    mlio.write_csv(res, path)
    lines = path.read_text().splitlines()
    assert lines[0].split(",")[:2] == ["t [s]", "muscle_length [m]"]
    assert len(lines) == 22
    table = np.loadtxt(path, delimiter=",", skiprows=1)
    np.testing.assert_allclose(table[:, 1], res.muscle_length, rtol=1e-9)


# --- writing: paths the system refuses, and arguments that are not what is written ---------


@pytest.fixture(scope="module")
def short_run():
    return ml.simulate(ml.Isometric(0.423, 0.048), ml.soleus(), duration=0.1, samples=11)


def _writers(res):
    """Each writer of a run, as a function of its path (or folder)."""
    return {
        "write_csv": lambda path: mlio.write_csv(res, path),
        "write_two_column": lambda path: mlio.write_two_column(res, path, "tendon_force"),
        "to_csv": res.to_csv,
        "to_anybody": lambda path: res.to_anybody(path, "tendon_force"),
        "write_anybody": lambda path: mlio.write_anybody(res, path),
    }


FILE_WRITERS = ["write_csv", "write_two_column", "to_csv", "to_anybody"]


def test_write_anybody_onto_a_file_or_under_a_file_is_refused_in_words(tmp_path, short_run):
    """Finding 5: FileExistsError and NotADirectoryError came out as they were."""
    a_file = write(tmp_path, "keep me\n", name="results")
    with pytest.raises(ValueError, match=rf"^{re.escape(str(a_file))}: cannot write AnyBody's "
                                         r"files: it is a file, not a folder; give the path of "
                                         r"a folder") as info:
        mlio.write_anybody(short_run, a_file)
    assert isinstance(info.value, OSError) and info.value.filename == str(a_file)
    with pytest.raises(ValueError, match=rf"{re.escape(str(a_file))} is a file, not a folder"):
        mlio.write_anybody(short_run, a_file / "sub")
    assert a_file.read_text() == "keep me\n"


@pytest.mark.parametrize("writer", FILE_WRITERS)
def test_a_file_writer_names_the_missing_folder_the_folder_and_the_file_in_the_way(
        tmp_path, short_run, writer):
    write_to = _writers(short_run)[writer]
    missing = tmp_path / "no-such-folder" / "r.txt"
    with pytest.raises(mlio.FileAccessError,
                       match=rf"^{re.escape(str(missing))}: cannot write the .* file: the folder "
                             rf"{re.escape(str(missing.parent))} does not exist; create it"):
        write_to(missing)
    with pytest.raises(mlio.FileAccessError, match=r"is a folder; give the path of a file in "
                                                   r"it"):
        write_to(tmp_path)
    a_file = write(tmp_path, "x\n", name="a_file")
    with pytest.raises(mlio.FileAccessError, match=rf"{re.escape(str(a_file))} is a file, not a "
                                                   r"folder"):
        write_to(a_file / "r.txt")


@pytest.mark.parametrize("writer", [*FILE_WRITERS, "write_anybody"])
@pytest.mark.parametrize("value", [v for v in NOT_PATHS if v is not None] + [None, ""], ids=repr)
def test_a_writer_refuses_what_is_not_a_path(tmp_path, monkeypatch, short_run, writer, value):
    monkeypatch.chdir(tmp_path)
    with pytest.raises(ValueError, match=r"must be a path \(a str or pathlib\.Path\)|the path "
                                         r"is empty"):
        _writers(short_run)[writer](value)
    assert list(tmp_path.iterdir()) == []  # nothing written, no folder made


@pytest.mark.parametrize("writer", [mlio.write_csv, mlio.write_two_column, mlio.write_anybody])
@pytest.mark.parametrize("value", [None, "a result", {"t": [0, 1]}], ids=repr)
def test_a_writer_refuses_what_is_not_a_result(tmp_path, writer, value):
    """Finding 5: write_anybody(None, "d") raised AttributeError, after making the folder."""
    target = tmp_path / "out"
    with pytest.raises(ValueError, match=rf"result must be a musclelab\.Result \(what "
                                         rf"ml\.simulate returns\), got {re.escape(repr(value))}"):
        writer(value, target)
    assert not target.exists()


def test_writers_still_write_to_an_open_text_file(short_run):
    import io

    for write_to in (lambda fh: mlio.write_csv(short_run, fh),
                     lambda fh: mlio.write_two_column(short_run, fh, "tendon_force")):
        buffer = io.StringIO()
        write_to(buffer)
        assert len(buffer.getvalue().splitlines()) in (11, 12)

"""`cosim report`: every image the HTML references exists and decodes; tables agree with summary.json."""

import json
from html.parser import HTMLParser

import matplotlib.image
import numpy as np
import pytest

from conftest import SCENARIOS, run_cli


class _Collect(HTMLParser):
    def __init__(self):
        super().__init__()
        self.images, self.cells, self.links = [], [], []
        self._in_cell = False

    def handle_starttag(self, tag, attrs):
        attrs = dict(attrs)
        if tag == "img":
            self.images.append(attrs["src"])
        if tag == "a":
            self.links.append(attrs["href"])
        self._in_cell = tag == "td"

    def handle_data(self, data):
        if self._in_cell:
            self.cells.append(data)


@pytest.fixture(scope="module")
def report(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("report")
    runs = []
    for rel in ("chapter3/table-3.1-slider-crank.yaml", "punch_press/table-5.5-5.6-constant-speed.yaml"):
        out = tmp / rel.replace("/", "-")
        assert run_cli("run", str(SCENARIOS / rel), "--out", str(out), "-q").returncode == 0
        runs.append(out)
    proc = run_cli("report", *map(str, runs), "--out", str(tmp / "report"))
    assert proc.returncode == 0, proc.stderr
    return tmp / "report", runs


def test_html_references_only_existing_images_that_decode(report):
    folder, _ = report
    parser = _Collect()
    parser.feed((folder / "index.html").read_text())
    # each scenario's torque, and every quantity its published rows are statistics of (Table 3.1: five joints and
    # the shaking moment; Tables 5.5-5.6: the joints A-D)
    assert {"table-3.1-slider-crank-torque.png", "table-3.1-slider-crank-joint_A.png",
            "table-5.5-5.6-constant-speed-torque.png"} <= set(parser.images)
    for src in parser.images:
        image = matplotlib.image.imread(folder / src)
        assert image.shape[0] > 100 and image.shape[1] > 100
    assert (folder / "report.md").is_file()


def test_report_tables_agree_with_summaries(report):
    folder, runs = report
    parser = _Collect()
    parser.feed((folder / "index.html").read_text())
    cells = set(parser.cells)
    for run in runs:
        summary = json.loads((run / "summary.json").read_text())
        for variant in summary["variants"].values():
            assert f"{variant['metrics']['torque_peak']:.4g}" in cells
            assert f"{variant['metrics']['joint_A_peak']:.4g}" in cells
    text = (folder / "index.html").read_text()
    assert "Provenance" in text and "git_commit" in text and "scenario" in text
    # the findings come first, then the verdict table of every published value, then the runs
    assert text.index("Findings by chapter") < text.index("Verdicts of every published value") < \
        text.index("<h2>The runs</h2>")
    assert "reproduced" in text and "fitted" in text  # Table 3.1 reproduces; the 70 % preload rows are fitted


def test_report_of_a_folder_without_results_is_an_input_error(tmp_path):
    proc = run_cli("report", str(tmp_path), "--out", str(tmp_path / "r"))
    assert proc.returncode == 2 and "no summary.json" in proc.stderr


def test_a_run_records_its_verdicts_and_says_them_per_variant(tmp_path):
    """`cosim run` of a scenario with published values ends with one line of verdict counts per variant;
    summary.json records each row's verdict, deviation and allowance, and the report reads those rows."""
    from conftest import SCENARIOS, run_cli
    from cosim.report.published import counts, published_rows
    from cosim.results.files import read_run
    out = tmp_path / "run"
    proc = run_cli("run", str(SCENARIOS / "chapter3/table-3.1-slider-crank.yaml"), "--out", str(out))
    assert proc.returncode == 0, proc.stderr
    summary = json.loads((out / "summary.json").read_text())
    recorded = summary["published_rows"]
    assert recorded and all({"verdict", "deviation", "allowance"} <= set(r) for r in recorded)
    rows = published_rows(read_run(out))
    assert [r.verdict for r in rows] == [r["verdict"] for r in recorded]
    for variant in summary["variants"]:
        mine = [r for r in rows if r.variant == variant]
        if mine:
            tally = ", ".join(f"{n} {v}" for v, n in counts(mine).items())
            assert f"table-3.1-slider-crank [{variant}]: published values: {tally}" in proc.stdout
    for r in recorded:
        assert r["deviation"] == (r["simulated"] - r["published"]) / r["published"]


def test_the_report_reads_at_a_glance(tmp_path, scenario_output):
    """index.html as a reader sees it (parsed): a scoreboard row per table or figure whose badge counts add
    up to its rows below, every in-page link lands on an id, every image exists."""
    from html.parser import HTMLParser
    from cosim.report.html import build_report

    class Page(HTMLParser):
        def __init__(self):
            super().__init__()
            self.ids, self.links, self.images, self.tables, self.cell, self.row = set(), [], [], [], None, None

        def handle_starttag(self, tag, attrs):
            a = dict(attrs)
            if "id" in a:
                self.ids.add(a["id"])
            if tag == "a" and a.get("href", "").startswith("#"):
                self.links.append(a["href"][1:])
            if tag == "img":
                self.images.append(a["src"])
            if tag == "table":
                self.tables.append([])
            if tag == "tr":
                self.row = []
                self.tables[-1].append(self.row)
            if tag in ("td", "th"):
                self.cell = ""

        def handle_data(self, data):
            if self.cell is not None:
                self.cell += data

        def handle_endtag(self, tag):
            if tag in ("td", "th") and self.cell is not None:
                self.row.append(self.cell.strip())
                self.cell = None

    folders = [scenario_output(s) for s in ("chapter3/table-3.1-slider-crank.yaml", "chapter3/table-3.4-scotch-yoke.yaml")]
    page = Page()
    page.feed(build_report(folders, tmp_path / "report").read_text())
    assert page.links and all(link in page.ids for link in page.links)
    assert all((tmp_path / "report" / src).is_file() for src in page.images)
    # one scoreboard per chapter (in the findings), their rows in the order of the verdict tables below
    boards = [t for t in page.tables if t and t[0] and t[0][0] == "table or figure"]
    scoreboard = [boards[0][0], *(row for board in boards for row in board[1:])]
    assert scoreboard[0] == ["table or figure", "reproduced", "fitted", "deviates", "not reproducible", "values",
                             "reproduced?"]
    verdict_tables = [t for t in page.tables if t and t[0] and t[0][0] == "source"]
    for (group, *numbers), rows in zip(scoreboard[1:], verdict_tables):
        assert sum(map(int, numbers[:4])) == int(numbers[4]) == len(rows) - 1, group
        assert [sum(r[8] == v for r in rows[1:]) for v in scoreboard[0][1:5]] == list(map(int, numbers[:4]))
        assert rows[0][3] == "unit" and all(r[3] for r in rows[1:])  # every row says its unit ("-": none)


def test_round_off_of_an_exact_zero_is_shown_as_zero(tmp_path, scenario_output):
    """The Scotch-yoke at resonance needs zero torque (Eq. 3.9); its 1e-15 N m of round-off is shown as 0
    beside the stated noise floor, never as a number (nor plotted as a wiggle)."""
    from cosim.report.html import _shown, build_report
    assert _shown(4e-16, 1.56) == "0 (< 2e-12)" and _shown(0.0123, 1.56) == "0.0123"
    page = build_report([scenario_output("chapter3/table-3.1-scotch-yoke.yaml")], tmp_path / "r").read_text()
    assert "0 (&lt; 2e-12)" in page and "e-15" not in page and "e-16" not in page


def test_a_compressed_time_series_reads_like_the_plain_one(tmp_path, scenario_output):
    """`cosim reproduce` writes timeseries.csv.gz; read_run checks its SHA-256 on the CSV text and the report
    reads it as the plain file."""
    import gzip
    from cosim.report.html import last_cycle_series
    from cosim.results.files import read_run
    from conftest import run_committed
    from cosim.results.files import summary_dict, write_results
    plain = scenario_output("chapter3/table-3.1-slider-crank.yaml")
    packed = tmp_path / "packed"
    scenario, runs = run_committed("chapter3/table-3.1-slider-crank.yaml")
    write_results(packed, summary_dict(scenario, runs.values(), 0.0), list(runs.values()), compress=True)
    assert sorted(p.name for p in packed.iterdir()) == ["summary.json", "timeseries.csv.gz"]
    assert gzip.decompress((packed / "timeseries.csv.gz").read_bytes()) == (plain / "timeseries.csv").read_bytes()
    windows = {v: d["window"] for v, d in read_run(packed)["summary"]["variants"].items()}
    a, b = (last_cycle_series(f, windows, ["torque"]) for f in (plain, packed))
    assert a.keys() == b.keys() and all((a[v]["torque"] == b[v]["torque"]).all() for v in a)
    (packed / "timeseries.csv.gz").write_bytes(gzip.compress(b"variant,time\n", 1))
    with pytest.raises(Exception, match="does not match"):
        read_run(packed)


def test_a_verdict_that_changed_since_the_last_report_is_marked(tmp_path, scenario_output):
    """The report keeps every row's verdict (verdicts.json); the next report into the same folder marks the
    rows whose verdict differs from it, and says how many."""
    import json

    from cosim.report.html import build_report
    folders = [scenario_output("chapter3/table-2.2-slider-crank.yaml")]  # its rows are all torque's: one figure
    out = tmp_path / "report"
    first = build_report(folders, out).read_text()
    assert "changed: was" not in first
    kept = json.loads((out / "verdicts.json").read_text())["rows"]
    key = next(k for k, v in kept.items() if v == "reproduced")
    kept[key] = "deviates"
    (out / "verdicts.json").write_text(json.dumps({"rows": kept}))
    second = build_report(folders, out).read_text()
    assert second.count("reproduced (changed: was deviates)") == 2  # the scenario's own table and the verdict table
    assert "1 of them changed verdict since the last report" in second and 'class="changed"' in second
    third = build_report(folders, out).read_text()
    assert "No verdict changed since the last report" in third


def test_the_coverage_table_counts_a_value_shown_twice_once(tmp_path, scenario_output):
    from cosim.report.html import build_report
    folders = [scenario_output(s) for s in ("chapter3/table-3.1-slider-crank.yaml", "chapter3/table-2.2-slider-crank.yaml")]
    page = build_report(folders, tmp_path / "r").read_text()
    coverage = (tmp_path / "r" / "coverage.md").read_text()
    assert "2 more rows show one of them again in another table" in page and "2 more rows" in coverage
    assert "](index.html#verdicts-" in coverage


def test_a_row_names_the_series_it_is_a_statistic_of():
    from cosim.report.row_plots import published_level, quantity_of
    header = ["time", "crank_angle", "torque", "joint_A_x", "joint_A_y", "crank_speed", "m1.P_el", "m2.P_el", "rod_force"]
    assert quantity_of("joint_A_peak", header).columns == ("joint_A_x", "joint_A_y")
    assert quantity_of("joint_A_x_rms", header).columns == ("joint_A_x",)
    assert quantity_of("speed_min", header).columns == ("crank_speed",)
    assert quantity_of("electrical_power_mean", header).columns == ("m1.P_el", "m2.P_el")
    assert quantity_of("rod_force_ptp", header).name == "rod_force"
    for not_a_series in ("work_per_cycle", "joint_B_peak", "resonance_speed", "rod_force_ptp @ 1 kg added, 215 rpm"):
        assert quantity_of(not_a_series, header) is None
    curve = np.array([1.0, -6.0, 2.0])
    assert published_level("peak", 5.0, curve) == -5.0 and published_level("peak", 5.0, -curve) == 5.0
    assert published_level("ptp", 7.0, curve) == 1.0 and published_level("min", -5.5, curve) == -5.5


def test_each_row_links_to_the_plot_of_its_quantity_which_gives_its_simulated_value(tmp_path, scenario_output):
    """A verdict row's link lands on the figure of the quantity it is a statistic of, and that quantity,
    recomputed over the plotted window from the recorded series, gives the row's simulated value: the plot
    shows what the row compares."""
    from html.parser import HTMLParser
    from cosim.report.html import build_report, last_cycle_series
    from cosim.report.published import published_rows
    from cosim.report.row_plots import anchor, quantity_of, split_metric
    from cosim.results.files import open_timeseries, read_run

    class Page(HTMLParser):
        def __init__(self):
            super().__init__()
            self.images, self.row_links, self.row = {}, [], None

        def handle_starttag(self, tag, attrs):
            a = dict(attrs)
            if tag == "img" and "id" in a:
                self.images[a["id"]] = a["src"]
            if tag == "tr":
                self.row = []
            if tag == "a" and self.row is not None and not self.row:
                self.row_links.append(a["href"])
                self.row.append(a["href"])

    folders = [scenario_output(s) for s in ("chapter3/table-3.1-scotch-yoke.yaml", "chapter3/table-3.4-slider-crank.yaml")]
    page = Page()
    page.feed(build_report(folders, tmp_path / "report").read_text())
    checked = 0
    for folder in folders:
        run = read_run(folder)
        name = run["summary"]["scenario"]
        with open_timeseries(folder) as fh:
            header = fh.readline().strip().split(",")
        windows = {v: d["window"] for v, d in run["summary"]["variants"].items()}
        series = last_cycle_series(folder, windows, header[1:])
        for r in published_rows(run):
            q = quantity_of(r.metric, header)
            target = anchor(name, q.name if q else "torque")
            assert f"#{target}" in page.row_links and (tmp_path / "report" / page.images[target]).is_file()
            if q is None:
                continue
            t, x = series[r.variant]["time"], q.values(series[r.variant])
            statistic = split_metric(r.metric)[1]
            value = {"peak": np.max(np.abs(x)), "max": np.max(x), "min": np.min(x), "ptp": np.ptp(x),
                     "rms": np.sqrt(np.trapezoid(x * x, t) / (t[-1] - t[0])), "mean": np.trapezoid(x, t) / (t[-1] - t[0])}[statistic]
            assert value == pytest.approx(r.simulated, rel=1e-6, abs=1e-9 * max(1.0, abs(r.published))), r.metric
            checked += 1
    assert checked >= 20


def test_every_row_says_the_reading_it_uses(tmp_path):
    """A row's reading: the metric's definition, then the scenario's published_reading (or the row's own
    reading) where the text leaves a choice; summary.json records it, the report shows it in its column."""
    from cosim.report.published import Row
    from cosim.results.metrics import metric_definition
    assert metric_definition("rod_force_ptp") == "largest minus least rod_force over the last full revolution"
    assert metric_definition("joint_A_x_rms") == "time RMS of joint_A_x over the last full revolution"
    assert metric_definition("work_positive_per_cycle").startswith("positive input work")
    row = Row("s", "v", "torque_rms", 1.0, 1.0, 0.0, 0.01, "reproduced", reading="speeds as the motor's")
    assert row.read_as == "time RMS of torque over the last full revolution; speeds as the motor's"
    assert Row("s", "v", "optimum", 1.0, 1.0, 0.0, 0.01, "reproduced", computed_by="chapter2").read_as == \
        "computed by the chapter2 study"
    text = (SCENARIOS / "chapter3/table-3.1-slider-crank.yaml").read_text()
    text = text.replace("published:", "published_reading: \"a reading for the test\"\npublished:", 1)
    path = tmp_path / "s.yaml"
    path.write_text(text)
    out = tmp_path / "out"
    assert run_cli("run", str(path), "--out", str(out), "-q").returncode == 0
    rows = json.loads((out / "summary.json").read_text())["published_rows"]
    assert rows and all(r["reading"] == "a reading for the test" for r in rows)
    assert run_cli("report", str(out), "--out", str(tmp_path / "r")).returncode == 0
    page = (tmp_path / "r" / "index.html").read_text()
    # stated once per table, under it; its rows refer to it by number
    assert "<th>reading</th>" in page and "; a reading for the test</li>" in page and "<td>[1]</td>" in page
    assert "; a reading for the test</td>" not in page


def test_the_scoreboard_groups_by_the_dissertations_table_or_figure():
    """A row's scoreboard group is the table or figure its source text names (a section only when it names
    neither), else the one its scenario is named after; the groups in the dissertation's order."""
    from cosim.report.html import _dissertation_item, _item_order
    from cosim.report.published import Row

    def item(source, where=""):
        return _dissertation_item(Row(source, "v", "m", 1.0, 1.0, 0.0, 0.01, "reproduced", where=where))
    assert item("table-3.1-slider-crank") == "Table 3.1"
    assert item("table-3.1-slider-crank", "Table 3.2") == "Table 3.2"
    assert item("fig-5.4-5.6-torque-speed", "Fig. 5.6b, text: approximately 300 W") == "Fig. 5.6"
    assert item("table-5.5-5.6-constant-speed") == "Tables 5.5-5.6"
    assert item("fig-3.26-in-line-slider-crank", "Section 3.10, text: approximately 32 rad/s (Fig. 3.26)") == "Fig. 3.26"
    assert item("design-table-3.3-strain-energy-slider-crank", "Section 3.4 text") == "Section 3.4"
    assert item("chapter4-scotch-yoke", "Table 4.6 k = 4116.08 N/m") == "Table 4.6"
    assert item("compressor-two-cylinder") == "compressor-two-cylinder"
    items = ["compressor-two-cylinder", "Tables 5.5-5.6", "Table 5.5", "Section 5.3.1", "Table 5.3", "Fig. 3.26",
             "Section 5.1.3", "Table 4.1"]
    assert sorted(items, key=_item_order) == ["Fig. 3.26", "Table 4.1", "Section 5.1.3", "Table 5.3", "Section 5.3.1",
                                              "Table 5.5", "Tables 5.5-5.6", "compressor-two-cylinder"]


def test_a_quantity_with_rows_of_many_variants_gets_several_figures_of_bounded_size(tmp_path):
    """At most MAX_PANELS panels a figure: the rows of more variants go to further figures, each row linking
    to the one that draws it."""
    from cosim.report.published import Row
    from cosim.report.row_plots import MAX_PANELS, anchor, parts
    rows = [Row("s", f"v{i}", m, 1.0, 1.0, 0.0, 0.01, "reproduced") for i in range(2 * MAX_PANELS + 3)
            for m in ("torque_peak", "torque_rms")]
    split = parts(rows)
    assert [len({r.variant for r in p}) for p in split] == [MAX_PANELS, MAX_PANELS, 3]
    assert sum(len(p) for p in split) == len(rows) and parts([]) == [[]]
    assert anchor("s", "torque") == "plot-s-torque" and anchor("s", "torque", 2) == "plot-s-torque-3"

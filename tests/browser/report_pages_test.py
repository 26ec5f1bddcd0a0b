#!/usr/bin/python3
"""The report pages (studies/io/report_page.hpp) in a real browser: headless Chromium.

Every shipped study folder of results/ is copied into a scratch folder and given its page by
`clutchopt page`; a small simulation study is run fresh (`clutchopt run`, which writes the page,
and `--no-html`, which does not); results/index.html is written by `clutchopt page --index`.
Each page must then
  - load from file:// with no console error and no view that failed to draw;
  - embed every CSV table as the file has it (each embedded row equal to the file's row of that
    number, the row count of the file stated) and summary.json unchanged;
  - draw one mark per embedded row in the views checked below (Pareto points, heat-map cells,
    DOE scatter-matrix points, fit points, Monte Carlo CDF points and histogram bars, Sobol
    bars, claims);
  - show a pointed-at design's values in the DOM (Pareto front, surface cell, DOE case, time
    cursor) and highlight a brushed DOE selection in every panel.
The expected values are read here from the CSV files and the embedded JSON, not from the page's
own drawing code.

Run by ctest (tests/CMakeLists.txt) as
  report_pages_test.py --clutchopt build-test/studies/clutchopt --source .
Exit 0 passed, 1 failed, 77 skipped (Chromium, chromedriver or Selenium not installed: the
message says which; scripts/install-dependencies.sh installs them).
With --screenshots DIR, one PNG per section kind is saved there (docs/report-page/).
"""
import argparse
import csv
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile
import time

FAILURES = []
# The page whose first section of a kind is pictured (default: the first complete one).
SCREENSHOT_PAGES = {'optimize': 'optimize_sizing', 'simulation': 'fresh', 'pareto': 'pareto_torque_margin'}


def check(condition, message):
    if not condition:
        FAILURES.append(message)
        print('FAIL: ' + message, flush=True)
    return condition


def close(a, b, rel=1e-9):
    a, b = float(a), float(b)
    return a == b or abs(a - b) <= rel * max(abs(a), abs(b)) + 1e-300


def as_float(v):
    try:
        x = float(v)
    except (TypeError, ValueError):
        return float('nan')
    return x


def finite(v):
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


def read_csv(path):
    with open(path, newline='', encoding='utf-8', errors='replace') as f:
        rows = [row for row in csv.reader(f) if row]
    return rows[0], rows[1:]


def cell_matches(embedded, text):
    if embedded is None:
        return text == ''
    if isinstance(embedded, str):
        return embedded == text
    return close(embedded, float(text), 0.0)  # the file's token: the same double exactly


def run(command, **kwargs):
    result = subprocess.run(command, capture_output=True, text=True, **kwargs)
    return result


def make_pages(clutchopt, source, work):
    """Copies the shipped study folders and writes their pages; returns the study names."""
    results = os.path.join(work, 'results')
    os.makedirs(results)
    names = []
    for name in sorted(os.listdir(os.path.join(source, 'results'))):
        folder = os.path.join(source, 'results', name)
        summary = os.path.join(folder, 'summary.json')
        if not os.path.isfile(summary):
            continue
        with open(summary, encoding='utf-8') as f:
            if json.load(f).get('kind') != 'study':
                continue
        shutil.copytree(folder, os.path.join(results, name), ignore=shutil.ignore_patterns('index.html'))
        names.append(name)
    shutil.copy(os.path.join(source, 'results', 'README.md'), os.path.join(results, 'README.md'))
    page = run([clutchopt, 'page'] + [os.path.join(results, n) for n in names])
    check(page.returncode == 0, 'clutchopt page exit code %d: %s' % (page.returncode, page.stderr[-2000:]))
    # A page that is not a study folder is refused with exit 2 and nothing written.
    stray = os.path.join(work, 'stray')
    os.makedirs(stray)
    refused = run([clutchopt, 'page', stray])
    check(refused.returncode == 2, 'clutchopt page on a foreign folder: exit %d, expected 2' % refused.returncode)
    check(not os.path.exists(os.path.join(stray, 'index.html')), 'clutchopt page wrote into a foreign folder')
    # A fresh run writes its page; --no-html does not.
    study = os.path.join(work, 'fresh.toml')
    with open(study, 'w', encoding='utf-8') as f:
        f.write('name = "fresh"\ndescription = "two short steps"\n[parameters]\nparameter_set = "paper"\n'
                '[[simulation]]\nname = "step"\ntitle = "a short step"\nduration_s = 0.3\nsetpoint = "motor_angle_rad"\n'
                'steps = [ { time_s = 0.05, value = 20.0 } ]\n'
                'variants = [ { label = "with spring", diaphragm = "upward" },\n'
                '             { label = "without spring", diaphragm = "upward", without_spring = true } ]\n')
    fresh = run([clutchopt, 'run', study, '--out', os.path.join(results, 'fresh')], cwd=work)
    check(fresh.returncode == 0, 'clutchopt run: exit %d: %s' % (fresh.returncode, fresh.stderr[-2000:]))
    check(os.path.isfile(os.path.join(results, 'fresh', 'index.html')), 'clutchopt run wrote no index.html')
    bare = run([clutchopt, 'run', study, '--out', os.path.join(work, 'bare'), '--no-html'], cwd=work)
    check(bare.returncode == 0, 'clutchopt run --no-html: exit %d: %s' % (bare.returncode, bare.stderr[-2000:]))
    check(os.path.isfile(os.path.join(work, 'bare', 'summary.json')), 'clutchopt run --no-html wrote no summary.json')
    check(not os.path.exists(os.path.join(work, 'bare', 'index.html')), 'clutchopt run --no-html wrote index.html')
    names.append('fresh')
    # A DOE of 10^5 cases (the shipped quasi-static cases repeated under new ids): its page is
    # sampled, says so, and stays small.
    large = os.path.join(results, 'doe_large')
    shutil.copytree(os.path.join(results, 'doe_sizing'), large, ignore=shutil.ignore_patterns('index.html', 'cases.sqlite'))
    header, rows = read_csv(os.path.join(large, 'quasi_static', 'cases.csv'))
    with open(os.path.join(large, 'quasi_static', 'cases.csv'), 'w', newline='', encoding='utf-8') as f:
        writer = csv.writer(f, lineterminator='\n')
        writer.writerow(header)
        for k in range(100000):
            writer.writerow([str(k)] + rows[k % len(rows)][1:])
    page = run([clutchopt, 'page', large])
    check(page.returncode == 0, 'clutchopt page on a 10^5-case DOE: exit %d: %s' % (page.returncode, page.stderr[-2000:]))
    size = os.path.getsize(os.path.join(large, 'index.html'))
    check(size < 3 * 1024 * 1024, 'the 10^5-case DOE page is %d bytes' % size)
    names.append('doe_large')
    index = run([clutchopt, 'page', '--index', results])
    check(index.returncode == 0, 'clutchopt page --index exit code %d: %s' % (index.returncode, index.stderr[-2000:]))
    return results, names


def start_browser(work):
    from selenium import webdriver
    from selenium.webdriver.chrome.options import Options
    from selenium.webdriver.chrome.service import Service
    options = Options()
    for argument in ['--headless=new', '--no-sandbox', '--disable-gpu', '--disable-dev-shm-usage', '--window-size=1400,1000',
                     '--user-data-dir=' + os.path.join(work, 'chromium-profile'), '--disable-extensions', '--no-first-run']:
        options.add_argument(argument)
    chromium = shutil.which('chromium') or '/usr/bin/chromium'
    options.binary_location = chromium
    options.set_capability('goog:loggingPrefs', {'browser': 'ALL'})
    driver = webdriver.Chrome(service=Service(shutil.which('chromedriver') or '/usr/bin/chromedriver'), options=options)
    driver.set_page_load_timeout(180)
    driver.set_script_timeout(60)
    return driver


def load(driver, path):
    driver.get('file://' + path)
    deadline = time.time() + 60
    while time.time() < deadline:
        if driver.execute_script("return document.body && document.body.getAttribute('data-ready')") == '1':
            break
        time.sleep(0.1)
    ready = driver.execute_script("return document.body.getAttribute('data-ready')") == '1'
    logs = driver.get_log('browser')
    return ready, [entry for entry in logs if entry.get('level') == 'SEVERE']


def check_embedded(name, folder, data):
    with open(os.path.join(folder, 'summary.json'), encoding='utf-8') as f:
        check(data['summary'] == json.load(f), '%s: the embedded summary differs from summary.json' % name)
    listed = sorted(p for p, _ in data['files'])
    on_disk = []
    for root, dirs, files in os.walk(folder):
        dirs[:] = [d for d in dirs if not d.startswith('.')]
        for f in files:
            rel = os.path.relpath(os.path.join(root, f), folder)
            if not f.startswith('.') and rel != 'index.html':
                on_disk.append(rel.replace(os.sep, '/'))
    check(listed == sorted(on_disk), '%s: the page lists %d files, the folder has %d' % (name, len(listed), len(on_disk)))
    cells = 0
    for path, table in data['tables'].items():
        header, rows = read_csv(os.path.join(folder, path))
        check(table['columns'] == header, '%s: %s: columns differ' % (name, path))
        check(table['rows_in_file'] == len(rows), '%s: %s: rows_in_file %d, the file has %d' % (name, path, table['rows_in_file'], len(rows)))
        numbers = table.get('row_numbers', list(range(len(table['rows']))))
        check(len(numbers) == len(table['rows']), '%s: %s: row_numbers do not match the rows' % (name, path))
        check(('sampling' in table) == (len(table['rows']) < len(rows)), '%s: %s: sampled without saying so' % (name, path))
        for embedded, number in zip(table['rows'], numbers):
            row = rows[number] + [''] * (len(header) - len(rows[number]))
            if not all(cell_matches(e, t) for e, t in zip(embedded, row)):
                check(False, '%s: %s: embedded row differs from file row %d' % (name, path, number))
                break
        cells += len(table['rows']) * len(header)
    limits = data['limits']
    # A table keeps at least least_rows rows, so a page may pass its budget by that much.
    allowance = sum(limits['least_rows'] * len(t['columns']) for t in data['tables'].values())
    check(cells <= limits['cells_per_page'] + allowance, '%s: %d embedded cells, more than the page budget' % (name, cells))


def count(driver, element, selector):
    """How many elements below `element` match `selector` (counted in the page: thousands of marks)."""
    return driver.execute_script('return arguments[0].querySelectorAll(arguments[1]).length', element, selector)


def hover_mark(driver, mark):
    """Points at the centre of `mark`; returns the data-row of the mark actually under the pointer
    there (another mark, a marker or a label may lie on top), or None."""
    hover(driver, mark)
    return driver.execute_script(
        "const b = arguments[0].getBoundingClientRect();"
        "const e = document.elementFromPoint(b.left + b.width / 2, b.top + b.height / 2);"
        "const m = e && e.closest('[data-row]');"
        "return m && m.closest('g') === arguments[0].closest('g') ? m.getAttribute('data-row') : null;", mark)


def css(value):
    return value.replace('\\', '\\\\').replace('"', '\\"')


def hover(driver, element, dx=0, dy=0):
    from selenium.webdriver.common.action_chains import ActionChains
    driver.execute_script("arguments[0].scrollIntoView({block: 'center', inline: 'nearest'})", element)
    ActionChains(driver).move_to_element_with_offset(element, dx, dy).perform()


def shown_values(panel):
    """The key-value cells of a detail panel: {data-key: text}."""
    return panel.parent.execute_script(
        "const out = {}; for (const td of arguments[0].querySelectorAll('td[data-key]')) out[td.getAttribute('data-key')] = td.textContent; return out;", panel)


def check_page_views(driver, name, data, screenshots, shot_kinds):
    from selenium.webdriver.common.by import By
    tables = data['tables']
    for section in data['summary'].get('sections', []):
        kind, folder = section['kind'], section['folder']
        element = driver.find_element(By.CSS_SELECTOR, 'section[data-folder="%s"]' % css(folder))
        where = '%s: %s [[%s]]' % (name, folder, kind)
        if kind == 'pareto' and folder + '/front.csv' in tables:
            t = tables[folder + '/front.csv']
            o1, o2 = (o['quantity'] for o in section['objectives'])
            c1, c2 = t['columns'].index(o1), t['columns'].index(o2)
            expected = sum(1 for r in t['rows'] if finite(r[c1]) and finite(r[c2]))
            marks = count(driver, element, 'g.points[data-table="%s"] .pt' % css(folder + '/front.csv'))
            check(marks == expected, '%s: %d front points drawn, %d rows' % (where, marks, expected))
            panel = element.find_element(By.CSS_SELECTOR, '[data-role=detail]')
            for r in sorted({0, len(t['rows']) // 2, len(t['rows']) - 1}):
                mark = element.find_element(By.CSS_SELECTOR, 'g.points[data-table="%s"] .pt[data-row="%d"]' % (css(folder + '/front.csv'), r))
                top = hover_mark(driver, mark)
                if top is None:
                    continue  # a marker (the knee, an optimum) lies on this point
                r = int(top)
                shown = shown_values(panel)
                check(panel.get_attribute('data-row') == str(r), '%s: hovering row %d shows row %s' % (where, r, panel.get_attribute('data-row')))
                check(shown.get('case_id') == str(t['rows'][r][t['columns'].index('case_id')]), '%s: row %d case_id not shown' % (where, r))
                check(close(shown.get(o1, 'nan'), t['rows'][r][c1]), '%s: row %d %s shown %s' % (where, r, o1, shown.get(o1)))
                check(shown.get('method') == t['rows'][r][t['columns'].index('method')], '%s: row %d method not shown' % (where, r))
                check(any(k.startswith('margin.') for k in shown), '%s: row %d margins not shown' % (where, r))
        if kind == 'surface' and folder + '/surface.csv' in tables:
            t = tables[folder + '/surface.csv']
            logs = (section.get('x', {}).get('log'), section.get('y', {}).get('log'))
            expected = sum(1 for r in t['rows'] if finite(r[0]) and finite(r[1]) and (not logs[0] or r[0] > 0) and (not logs[1] or r[1] > 0))
            cells = count(driver, element, 'g.cells rect.cell')
            check(cells == expected, '%s: %d cells drawn, %d rows' % (where, cells, expected))
            r = int(hover_mark(driver, element.find_element(By.CSS_SELECTOR, 'g.cells rect.cell[data-row="%d"]' % (len(t['rows']) // 3))) or -1)
            shown = shown_values(element.find_element(By.CSS_SELECTOR, '[data-role=detail]'))
            check(r >= 0 and close(shown.get(t['columns'][2], 'nan'), t['rows'][r][2]), '%s: cell %d shows %s, the row has %s' % (where, r, shown.get(t['columns'][2]), t['rows'][r][2]))
        if kind == 'optimum_surface' and folder + '/cells.csv' in tables:
            t = tables[folder + '/cells.csv']
            maps = element.find_elements(By.CSS_SELECTOR, 'g.cells')
            check(len(maps) == 2, '%s: %d heat maps, expected the optimum and the active sets' % (where, len(maps)))
            for m in maps:
                check(m.get_attribute('data-drawn') == str(len(t['rows'])), '%s: %s cells drawn, %d rows' % (where, m.get_attribute('data-drawn'), len(t['rows'])))
            r = int(hover_mark(driver, maps[0].find_element(By.CSS_SELECTOR, 'rect.cell[data-row="%d"]' % (len(t['rows']) // 2))) or -1)
            shown = shown_values(element.find_element(By.CSS_SELECTOR, '[data-role=detail]'))
            col = t['columns'].index
            check(r >= 0 and shown.get('active_set') == (t['rows'][r][col('active_set')] or '—'), '%s: cell %d active set shown %r' % (where, r, shown.get('active_set')))
            check(close(shown.get(section['objective']['column'], 'nan'), t['rows'][r][col(section['objective']['column'])]), '%s: cell %d objective not shown' % (where, r))
        if kind == 'doe' and folder + '/cases.csv' in tables:
            check_doe(driver, element, where, tables[folder + '/cases.csv'])
        if kind == 'fit' and folder + '/points.csv' in tables:
            t = tables[folder + '/points.csv']
            x, y = t['columns'].index('travel_mm'), t['columns'].index('force_N')
            expected = sum(1 for r in t['rows'] if finite(r[x]) and finite(r[y]))
            groups = element.find_elements(By.CSS_SELECTOR, '[data-chart=fit] g.points')
            check(len(groups) == 1 and groups[0].get_attribute('data-drawn') == str(expected), '%s: fit points drawn %s, rows %d' % (where, [g.get_attribute('data-drawn') for g in groups], expected))
            r = int(hover_mark(driver, groups[0].find_element(By.CSS_SELECTOR, '.pt[data-row="3"]')) or -1)
            shown = shown_values(element.find_element(By.CSS_SELECTOR, '[data-role=detail]'))
            check(r >= 0 and close(shown.get('residual_N', 'nan'), t['rows'][r][t['columns'].index('residual_N')]), '%s: point %d residual not shown' % (where, r))
        if kind == 'montecarlo' and folder + '/cdf.csv' in tables:
            cdf, hist = tables[folder + '/cdf.csv'], tables.get(folder + '/histograms.csv')
            outputs = list(dict.fromkeys(r[cdf['columns'].index('output')] for r in cdf['rows']))
            stats = tables[folder + '/statistics.csv']
            order = [r[stats['columns'].index('output')] for r in stats['rows']]
            for out in outputs:
                k = order.index(out)
                expected = sum(1 for r in cdf['rows'] if r[1] == out and finite(r[2]) and finite(r[3]))
                drawn = count(driver, element, '[data-chart="cdf-%d"] g.points .pt' % k)
                check(drawn == expected, '%s: %s: %d CDF points drawn, %d rows' % (where, out, drawn, expected))
                if hist:
                    hc = hist['columns']
                    hexp = sum(1 for r in hist['rows'] if r[hc.index('output')] == out and finite(r[hc.index('count')]))
                    bars = count(driver, element, '[data-chart="hist-%d"] rect.bar' % k)
                    check(bars == hexp, '%s: %s: %d histogram bars, %d rows' % (where, out, bars, hexp))
            limits = element.find_elements(By.CSS_SELECTOR, 'table[data-table=limits] tbody tr')
            check(len(limits) == len(tables[folder + '/limits.csv']['rows']), '%s: limits table rows' % where)
        if kind == 'sensitivity' and folder + '/indices.csv' in tables:
            t = tables[folder + '/indices.csv']
            c = t['columns']
            expected = sum(finite(r[c.index('first_order_1')]) + finite(r[c.index('total_1')]) for r in t['rows'])
            bars = count(driver, element, '[data-chart^="sobol-"] rect.bar')
            check(bars == expected, '%s: %d Sobol bars, %d indices' % (where, bars, expected))
        if kind == 'report' and folder + '/claims.csv' in tables:
            rows = count(driver, element, 'table[data-table=claims] > tbody > tr')
            check(rows == len(tables[folder + '/claims.csv']['rows']), '%s: %d claims shown, %d rows' % (where, rows, len(tables[folder + '/claims.csv']['rows'])))
        if kind == 'simulation':
            check_simulation(driver, element, where, section, tables)
        complete = not driver.execute_script("return arguments[0].textContent.includes('is not in this folder')", element)
        preferred = SCREENSHOT_PAGES.get(kind)
        if screenshots and kind not in shot_kinds and complete and (preferred is None or preferred == name):
            driver.execute_script("arguments[0].scrollIntoView()", element)
            hover(driver, element.find_element(By.TAG_NAME, 'h2'))  # the pointer off the marks: no tooltip in the picture
            # The DOE's picture is its scatter matrix with the brushed selection (the main effects are above it).
            shot = element.find_element(By.CSS_SELECTOR, '.matrix').find_element(By.XPATH, '../..') if kind == 'doe' else element
            driver.execute_script("arguments[0].scrollIntoView(); document.getElementById('tooltip').style.display = 'none'", shot)
            time.sleep(0.2)
            shot.screenshot(os.path.join(screenshots, kind + '.png'))
            shot_kinds.add(kind)


def check_doe(driver, element, where, t):
    from selenium.webdriver.common.action_chains import ActionChains
    from selenium.webdriver.common.by import By
    canvases = element.find_elements(By.CSS_SELECTOR, '.matrix canvas')
    check(len(canvases) > 0, '%s: no scatter matrix' % where)
    cols = t['columns']
    panels = driver.execute_script("return [...arguments[0].querySelectorAll('.matrix canvas')].map(c => "
                                   "[c.getAttribute('data-x'), c.getAttribute('data-y'), c.getAttribute('data-drawn')])", element)
    for xc, yc, drawn in panels:
        x, y = cols.index(xc), cols.index(yc)
        expected = sum(1 for r in t['rows'] if finite(r[x]) and finite(r[y]))
        check(drawn == str(expected), '%s: panel %s x %s drew %s of %d rows' % (where, xc, yc, drawn, expected))
    # Hover a case: the panel shows that case (the nearest drawn point to the pointer).
    canvas = canvases[0]
    driver.execute_script("arguments[0].scrollIntoView({block: 'center'})", canvas)
    r = next(k for k, row in enumerate(t['rows']) if finite(row[cols.index(canvas.get_attribute('data-x'))]) and finite(row[cols.index(canvas.get_attribute('data-y'))]))
    px, py = driver.execute_script('return arguments[0].pointAt(arguments[1])', canvas, r)
    w, hgt = canvas.size['width'], canvas.size['height']
    ActionChains(driver).move_to_element_with_offset(canvas, round(px - w / 2), round(py - hgt / 2)).perform()
    panel = element.find_element(By.CSS_SELECTOR, '[data-role=detail]')
    shown_row = panel.get_attribute('data-row')
    check(shown_row is not None, '%s: hovering a case showed nothing' % where)
    if shown_row is not None:
        k = int(shown_row)
        qx, qy = driver.execute_script('return arguments[0].pointAt(arguments[1])', canvas, k)
        check(abs(qx - px) <= 2 and abs(qy - py) <= 2, '%s: the case shown is not the one under the pointer' % where)
        shown = shown_values(panel)
        for c in (canvas.get_attribute('data-x'), canvas.get_attribute('data-y')):
            check(close(shown.get(c, 'nan'), t['rows'][k][cols.index(c)]), '%s: case %d %s shown %s' % (where, k, c, shown.get(c)))
    # Brush a rectangle: the same cases are highlighted in every panel and listed.
    ActionChains(driver).move_to_element_with_offset(canvas, -w // 2 + 5, -hgt // 2 + 5).click_and_hold().move_by_offset(w // 3, hgt // 3).release().perform()
    info = element.find_element(By.CSS_SELECTOR, '[data-role=selection]')
    selected = int(info.get_attribute('data-selected') or 0)
    check(selected > 0, '%s: a brushed rectangle selected no case' % where)
    panels = driver.execute_script("return [...arguments[0].querySelectorAll('.matrix canvas')].map(c => "
                                   "[c.getAttribute('data-x'), c.getAttribute('data-y'), c.getAttribute('data-drawn'), c.getAttribute('data-selected')])", element)
    for xc, yc, drawn, chosen in panels:
        if drawn == str(len(t['rows'])):  # a panel with every case drawn shows every selected one
            check(chosen == str(selected), '%s: %s selected in one panel, %s in %s x %s' % (where, selected, chosen, xc, yc))
    listed = info.find_elements(By.CSS_SELECTOR, 'tbody tr')
    check(len(listed) == min(selected, 200), '%s: %d cases listed for %d selected' % (where, len(listed), selected))


def check_simulation(driver, element, where, section, tables):
    from selenium.webdriver.common.by import By
    runs = [(v['label'], tables[v['trajectory']]) for v in section.get('variants', []) if v.get('trajectory') in tables]
    charts = element.find_elements(By.CSS_SELECTOR, '[data-chart="time-normal_force_N"]')
    if not runs:
        return
    check(len(charts) == 1, '%s: no normal-force chart' % where)
    if not charts:
        return
    lines = charts[0].find_elements(By.CSS_SELECTOR, 'path.line')
    check(len(lines) == len(runs), '%s: %d normal-force lines for %d trajectories' % (where, len(lines), len(runs)))
    hover(driver, charts[0].find_element(By.CSS_SELECTOR, 'svg'), 60, 0)
    readout = element.find_element(By.CSS_SELECTOR, '[data-role=cursor]')
    t_shown = readout.get_attribute('data-x')
    check(t_shown is not None, '%s: the time cursor shows nothing' % where)
    if t_shown is None:
        return
    shown = shown_values(readout)
    for label, t in runs:
        c = t['columns']
        row = min(t['rows'], key=lambda r: abs(r[c.index('time_s')] - float(t_shown)))
        key = 'normal_force_N — ' + label
        check(close(shown.get(key, 'nan'), row[c.index('normal_force_N')]), '%s: %s at t = %s shown %s, the row has %s' % (where, key, t_shown, shown.get(key), row[c.index('normal_force_N')]))
    # One cursor for the section: every chart of it draws the line at the same time.
    cursors = element.find_elements(By.CSS_SELECTOR, 'line.cursor')
    xs = {c.get_attribute('visibility') for c in cursors}
    check(xs == {'visible'}, '%s: the cursor is not drawn in every chart of the section' % where)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--clutchopt', required=True)
    parser.add_argument('--source', required=True)
    parser.add_argument('--screenshots', default='')
    parser.add_argument('--keep', action='store_true', help='keep the scratch folder (its path is printed)')
    args = parser.parse_args()
    try:
        import selenium  # noqa: F401
    except ImportError:
        print('SKIPPED: python3-selenium is not installed (apt-get install python3-selenium; scripts/install-dependencies.sh)')
        return 77
    missing = [p for p in ('chromium', 'chromedriver') if not (shutil.which(p) or os.path.exists('/usr/bin/' + p))]
    if missing:
        print('SKIPPED: not installed: %s (apt-get install chromium chromium-driver; scripts/install-dependencies.sh)' % ', '.join(missing))
        return 77
    work = tempfile.mkdtemp(prefix='report_page_browser_')
    start = time.time()
    driver = None
    names = []
    try:
        results, names = make_pages(os.path.abspath(args.clutchopt), os.path.abspath(args.source), work)
        print('pages written in %.1f s' % (time.time() - start), flush=True)
        driver = start_browser(work)
        if args.screenshots:
            os.makedirs(args.screenshots, exist_ok=True)
        shot_kinds = set()
        for name in names:
            folder = os.path.join(results, name)
            page = os.path.join(folder, 'index.html')
            if not check(os.path.isfile(page), '%s: no index.html' % name):
                continue
            loaded = time.time()
            ready, errors = load(driver, page)
            check(ready, '%s: the page did not finish drawing' % name)
            check(not errors, '%s: console errors: %s' % (name, [e['message'][:300] for e in errors]))
            failed = driver.execute_script("return [...document.querySelectorAll('.view-error')].map(e => e.textContent)")
            check(not failed, '%s: views not drawn: %s' % (name, failed))
            data = json.loads(driver.execute_script("return document.getElementById('clutchopt-data').textContent"))
            check_embedded(name, folder, data)
            check_page_views(driver, name, data, args.screenshots, shot_kinds)
            if name == 'doe_large':
                notes = driver.execute_script("return [...document.querySelectorAll('[data-sampled]')].map(e => e.getAttribute('data-sampled'))")
                check('quasi_static/cases.csv' in notes, 'doe_large: no note that quasi_static/cases.csv is sampled (notes: %s)' % notes)
                check(time.time() - loaded < 60, 'doe_large: the page took %.0f s' % (time.time() - loaded))
            print('%-28s %6.1f kB  %.1f s' % (name, os.path.getsize(page) / 1024, time.time() - loaded), flush=True)
        # The index links every study's page.
        driver.get('file://' + os.path.join(results, 'index.html'))
        errors = [e for e in driver.get_log('browser') if e.get('level') == 'SEVERE']
        check(not errors, 'results/index.html: console errors: %s' % errors)
        from selenium.webdriver.common.by import By
        links = {a.get_attribute('data-study') for a in driver.find_elements(By.CSS_SELECTOR, 'tr[data-study]')}
        check(links == set(names), 'results/index.html lists %s, expected %s' % (sorted(links), sorted(names)))
        for a in driver.find_elements(By.CSS_SELECTOR, 'a.study-link'):
            check(a.get_attribute('href').endswith('/index.html'), 'results/index.html: %s does not link a page' % a.get_attribute('href'))
        if args.screenshots:
            driver.find_element(By.TAG_NAME, 'main').screenshot(os.path.join(args.screenshots, 'results-index.png'))
    finally:
        if driver:
            driver.quit()
        if args.keep:
            print('scratch folder kept: ' + work)
        else:
            shutil.rmtree(work, ignore_errors=True)
    print('%d pages checked in %.1f s; %d failure(s)' % (len(names), time.time() - start, len(FAILURES)))
    print('%d passed, %d failed' % (1 if not FAILURES else 0, 1 if FAILURES else 0))
    return 1 if FAILURES else 0


if __name__ == '__main__':
    sys.exit(main())

#!/usr/bin/env python3
"""Opens a report's index.html in headless Chromium (Selenium + chromedriver) and checks
that every image loaded (naturalWidth > 0) and that the tables are there; saves a
screenshot of the whole page.

  browser_check.py REPORT_DIR/index.html SCREENSHOT.png [--min-images N] [--min-tables N]
                   [--first-section TITLE] [--first-table-has TEXT ...] [--top-screenshot FILE]

--first-section: the page's first h2 must read TITLE (the report answers first);
--first-table-has: the first table below it holds each TEXT; --top-screenshot: the top
of the page as a reader first sees it (1280 x 1000).

Exit 0: checks passed; 1: a check failed; 77: Chromium, chromedriver or Selenium is not
available here (ctest reports the test as skipped, with the reason on stderr).
"""
import argparse
import os
import shutil
import sys

SKIP = 77


def skip(why):
    print("SKIPPED: " + why, file=sys.stderr)
    sys.exit(SKIP)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("html")
    ap.add_argument("screenshot")
    ap.add_argument("--min-images", type=int, default=1)
    ap.add_argument("--min-tables", type=int, default=1)
    ap.add_argument("--first-section")
    ap.add_argument("--first-table-has", action="append", default=[])
    ap.add_argument("--top-screenshot")
    a = ap.parse_args()
    try:
        from selenium import webdriver
        from selenium.webdriver.chrome.options import Options
        from selenium.webdriver.chrome.service import Service
    except ImportError as e:
        skip("python3-selenium is not installed (%s); scripts/setup --test-deps installs it" % e)
    browser = next((b for b in ("chromium", "chromium-browser", "google-chrome") if shutil.which(b)), None)
    driver_path = shutil.which("chromedriver") or "/usr/lib/chromium/chromedriver"
    if browser is None or not os.path.exists(driver_path):
        skip("chromium and chromedriver are not installed (Debian: chromium, chromium-driver)")
    opts = Options()
    opts.binary_location = shutil.which(browser)
    for flag in ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
                 "--window-size=1280,1000", "--allow-file-access-from-files"):
        opts.add_argument(flag)
    try:
        drv = webdriver.Chrome(service=Service(driver_path), options=opts)
    except Exception as e:  # no display, sandbox or shared memory: cannot run here
        skip("Chromium cannot start here: %s" % str(e).splitlines()[0])
    try:
        drv.get("file://" + os.path.abspath(a.html))
        drv.execute_script("return document.readyState")
        # Wait for the images to finish (they are local files or data URIs).
        drv.set_script_timeout(20)
        images = drv.execute_async_script("""
            const done = arguments[arguments.length - 1];
            const imgs = Array.from(document.images);
            Promise.all(imgs.map(i => i.complete ? 1 : new Promise(r => { i.onload = r; i.onerror = r; })))
              .then(() => done(imgs.map(i => [i.getAttribute('src').slice(0, 60), i.naturalWidth, i.naturalHeight])));
        """)
        tables = drv.execute_script("return Array.from(document.querySelectorAll('table')).map(t => t.rows.length)")
        first = drv.execute_script("""
            const h = document.querySelector('h2');
            if (!h) return [null, null, 0];
            let n = h.nextElementSibling;
            while (n && n.tagName !== 'TABLE' && n.tagName !== 'H2') n = n.nextElementSibling;
            const t = n && n.tagName === 'TABLE' ? n.innerText : null;
            return [h.innerText, t, h.getBoundingClientRect().top];
        """)
        if a.top_screenshot:
            drv.save_screenshot(a.top_screenshot)
        title = drv.title
        height = drv.execute_script("return document.body.scrollHeight")
        drv.set_window_size(1280, max(1000, min(int(height) + 50, 16000)))
        drv.save_screenshot(a.screenshot)
    finally:
        drv.quit()
    failed = False
    for src, w, h in images:
        if not w > 0:
            print("image did not load: %s" % src, file=sys.stderr)
            failed = True
    if len(images) < a.min_images:
        print("%d images, expected at least %d" % (len(images), a.min_images), file=sys.stderr)
        failed = True
    if len(tables) < a.min_tables or any(rows < 2 for rows in tables):
        print("tables (rows each): %s, expected at least %d with a header and a row" % (tables, a.min_tables),
              file=sys.stderr)
        failed = True
    if a.first_section is not None:
        if first[0] != a.first_section:
            print("first section %r, expected %r" % (first[0], a.first_section), file=sys.stderr)
            failed = True
        elif first[2] > 1000:
            print("first section starts %d px down: below the first screen" % first[2], file=sys.stderr)
            failed = True
        for text in a.first_table_has:
            if first[1] is None or text not in first[1]:
                print("the first section's table lacks %r: %r" % (text, first[1]), file=sys.stderr)
                failed = True
    print("title %r, %d images loaded (%s), %d tables, screenshot %s" %
          (title, sum(1 for _, w, _ in images if w > 0), ", ".join("%dx%d" % (w, h) for _, w, h in images),
           len(tables), a.screenshot))
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()

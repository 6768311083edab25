"""The confirmation page in headless Chromium, without the simulated table: the keys, the
guard after a new question, single-switch scanning, users, speech, contrast and size of
the targets, the token passed on by the page."""
import json
import re
import time

import httpx2 as httpx
import pytest

from intent.harness.serve import browser
from intent.harness.serve.server import Options, Served, build_controller

PAIR = {"objects": ["bottle", "mug"]}


@pytest.fixture(scope="module")
def chrome():
    try:
        browser.check()
    except browser.BrowserMissing as exc:
        pytest.fail(str(exc), pytrace=False)
    with browser.chromium() as driver:
        yield driver


@pytest.fixture
def served(tmp_path):
    controller = build_controller(Options(sim=False, profiles=tmp_path, user="ann"))
    server = Served(controller, port=0).start()
    yield server
    server.stop()
    controller.close()


def open_page(driver, server, scanning=False):
    driver.get(server.url)
    driver.execute_script("localStorage.clear();"
                          + ("localStorage.setItem('scanning', '1');" if scanning else ""))
    driver.get(server.url)
    browser.wait_until(driver, "return document.body.dataset.connected === '1'",
                       what="the push channel")


def point(server, body=PAIR):
    headers = {"Authorization": f"Bearer {server.token}"} if server.token else {}
    return httpx.post(server.base + "/api/point", json=body, headers=headers).json()


def shown(driver, after=""):
    return browser.wait_until(
        driver, f"const id = document.getElementById('sentence').dataset.id;"
                f"return id && id !== {json.dumps(str(after))} ? id : null",
        what="a new proposal")


def rank(driver):
    return int(re.search(r"Proposal (\d+) of", driver.find_element("id", "keys").text).group(1))


def test_the_browser_missing_is_a_one_line_error_saying_how_to_install(monkeypatch, tmp_path):
    monkeypatch.setattr(browser, "CHROMIUM", tmp_path / "no-chromium")
    with pytest.raises(browser.BrowserMissing, match=r"no-chromium not found: .*apt-get "
                                                     r"install -y chromium chromium-driver"):
        browser.check()


def test_keys_answer_and_a_press_right_after_a_new_question_answers_nothing(chrome, served):
    open_page(chrome, served)
    point(served)
    first = shown(chrome)
    assert chrome.find_element("id", "sentence").text == "Pour from the bottle into the mug?"
    time.sleep(0.6)                                      # past the guard of the first question
    # Escape refuses; a second Escape in the same moment (a tremor, a bounce) is inside the
    # guard of the question it brought up, and answers nothing.
    chrome.execute_script("""
        const fire = () => document.dispatchEvent(new KeyboardEvent('keydown', {key: 'Escape'}));
        window.__seen = null;
        new MutationObserver((_, obs) => { obs.disconnect(); window.__seen = performance.now();
                                          fire(); })
            .observe(document.getElementById('sentence'), {attributes: true});
        fire();""")
    second = shown(chrome, after=first)
    assert rank(chrome) == 2
    time.sleep(0.8)
    state = httpx.get(served.base + "/api/state").json()
    assert len(state["refused"]) == 1 and state["proposal"]["rank"] == 2
    # past the guard, Backspace refuses too, then Enter accepts
    browser.press(chrome, "\ue003")                       # Backspace
    third = shown(chrome, after=second)
    assert rank(chrome) == 3
    time.sleep(0.6)
    browser.press(chrome, "\ue007")                       # Enter
    browser.wait_until(chrome, "return document.getElementById('yes').disabled",
                       what="the answers closed")
    state = httpx.get(served.base + "/api/state").json()
    assert state["accepted"]["rank"] == 3 and len(state["refused"]) == 2
    assert chrome.find_element("id", "sentence").text.startswith("Yes: ")
    assert int(third) > int(second) > int(first)
    assert len(json.loads(served.controller.users.path("ann").read_text())["history"]) == 1


def test_not_the_mug_is_a_button_under_the_selection(chrome, served):
    open_page(chrome, served)
    point(served)
    shown(chrome)
    buttons = chrome.find_elements("css selector", "#not-objects button")
    assert [b.text for b in buttons] == ["Not the bottle", "Not the mug"]
    buttons[1].click()
    browser.wait_until(chrome, "return document.querySelectorAll('#not-objects button')"
                               ".length === 1", what="the mug out of the selection")
    state = httpx.get(served.base + "/api/state").json()
    assert state["selected"] == ["bottle"] and state["not_objects"] == ["mug"]
    assert state["proposal"]["objects"] == ["bottle"]
    assert "Not the mug" in chrome.find_element("id", "message").text


def test_scanning_moves_the_focus_on_the_users_timer_and_the_switch_chooses(chrome, served):
    open_page(chrome, served, scanning=True)
    assert chrome.find_element("id", "interval").text == "1.5 s"
    for _ in range(4):                                   # 1.5 -> 1.25 -> 1 -> 0.75 -> 0.5 s
        chrome.find_element("id", "faster").click()
    assert chrome.find_element("id", "interval").text == "0.5 s"
    point(served)
    shown(chrome)
    # the focus starts on Yes and moves every 0.5 s: watched for 2.2 s
    seen = chrome.execute_async_script("""
        const done = arguments[arguments.length - 1], out = [];
        const t0 = performance.now();
        const tick = setInterval(() => {
            out.push([performance.now() - t0, document.body.dataset.scanFocus]);
            if (performance.now() - t0 > 2200) { clearInterval(tick); done(out); } }, 20);""")
    focus = [f for _, f in seen]
    changes = sum(a != b for a, b in zip(focus, focus[1:]))
    assert focus[0] == "yes" and set(focus) == {"yes", "no"}
    assert 3 <= changes <= 5                             # about 2.2 / 0.5 moves
    # the switch (Space) while No is ringed refuses; while Yes is ringed accepts
    browser.wait_until(chrome, "return document.body.dataset.scanFocus === 'no'",
                       every=0.01, what="No ringed")
    browser.press(chrome, " ")
    browser.wait_until(chrome, "return document.getElementById('refused').children.length === 1",
                       what="one refusal")
    browser.wait_until(chrome, "return document.body.dataset.scanFocus === 'no'",
                       every=0.01, what="No ringed")
    browser.wait_until(chrome, "return document.body.dataset.scanFocus === 'yes'",
                       every=0.01, what="Yes ringed")
    browser.press(chrome, " ")
    browser.wait_until(chrome, "return document.getElementById('yes').disabled",
                       what="the answers closed")
    state = httpx.get(served.base + "/api/state").json()
    assert state["accepted"]["rank"] == 2 and [r["rank"] for r in state["refused"]] == [1]
    # the setting stays with the browser
    chrome.refresh()
    assert chrome.find_element("id", "interval").text == "0.5 s"
    assert chrome.find_element("id", "scanning").is_selected()


def test_a_user_is_created_on_the_page_and_speech_is_offered(chrome, served):
    open_page(chrome, served)
    chrome.find_element("id", "new-user").send_keys("carol")
    chrome.find_element("id", "add-user").click()
    browser.wait_until(chrome, "return document.getElementById('user').value === 'carol'",
                       what="carol chosen")
    assert served.controller.users.path("carol").is_file()
    assert httpx.get(served.base + "/api/state").json()["user"] == "carol"
    names = [o.text for o in chrome.find_elements("css selector", "#user option")]
    assert names == ["ann", "carol"]
    # a bad name is refused in one line on the page, and nothing changes
    chrome.find_element("id", "new-user").send_keys("no/slash")
    chrome.find_element("id", "add-user").click()
    message = browser.wait_until(
        chrome, "return document.getElementById('message').textContent", what="the refusal")
    assert "user name" in message and httpx.get(served.base + "/api/state").json()["user"] == "carol"
    # speech: offered where espeak-ng is installed, off until turned on
    assert chrome.find_element("id", "speech-box").is_displayed()
    assert not chrome.find_element("id", "speech").is_selected()
    point(served)
    shown(chrome)
    assert chrome.execute_script("return document.getElementById('voice').src") == ""
    chrome.find_element("id", "speech").click()
    src = browser.wait_until(chrome, "return document.getElementById('voice').src",
                             what="the voice's source")
    assert "/api/speech.wav" in src
    sound = httpx.get(src)
    assert sound.headers["content-type"] == "audio/wav" and sound.content[:4] == b"RIFF"


def _luminance(rgb):
    def channel(c):
        c /= 255
        return c / 12.92 if c <= 0.04045 else ((c + 0.055) / 1.055) ** 2.4
    r, g, b = (channel(float(v)) for v in rgb)
    return 0.2126 * r + 0.7152 * g + 0.0722 * b


def contrast(fg, bg):
    """WCAG 2 contrast ratio of two CSS rgb() colours."""
    a, b = sorted((_luminance(re.findall(r"[\d.]+", c)[:3]) for c in (fg, bg)), reverse=True)
    return (a + 0.05) / (b + 0.05)


def test_the_targets_are_large_and_the_text_contrast_is_wcag_aaa(chrome, served):
    open_page(chrome, served)
    point(served)
    shown(chrome)
    look = chrome.execute_script("""
        const css = (id) => getComputedStyle(document.getElementById(id));
        const box = (id) => document.getElementById(id).getBoundingClientRect();
        return {page: css('sentence').color, bg: getComputedStyle(document.body).backgroundColor,
                sentence_px: parseFloat(css('sentence').fontSize),
                yes: [css('yes').color, css('yes').backgroundColor, box('yes').width, box('yes').height,
                      parseFloat(css('yes').fontSize)],
                no: [css('no').color, css('no').backgroundColor, box('no').width, box('no').height,
                     parseFloat(css('no').fontSize)]};""")
    assert contrast(look["page"], look["bg"]) >= 7.0
    assert look["sentence_px"] >= 40
    for fg, bg, width, height, font_px in (look["yes"], look["no"]):
        assert contrast(fg, bg) >= 7.0, (fg, bg)
        assert width >= 300 and height >= 170 and font_px >= 60


def test_the_page_passes_its_token_on(chrome, tmp_path):
    controller = build_controller(Options(sim=False, profiles=tmp_path))
    server = Served(controller, host="127.0.0.2", port=0).start()
    try:
        assert server.token and httpx.get(server.base + "/api/state").status_code == 401
        open_page(chrome, server)
        point(server)
        shown(chrome)
        assert chrome.find_element("id", "sentence").text == "Pour from the bottle into the mug?"
        chrome.find_element("id", "yes").click()
        browser.wait_until(chrome, "return document.getElementById('yes').disabled",
                           what="the answers closed")
        state = httpx.get(server.base + "/api/state",
                          headers={"Authorization": f"Bearer {server.token}"}).json()
        assert state["accepted"]["rank"] == 1
    finally:
        server.stop()
        controller.close()

/* Book-wide behaviour of `parachute` (issue 34), loaded on every page (_config.yml).
 *
 * A table wider than the column scrolls inside its container; this marks each such container
 * with the class "pc-wide" (a fade at the edge the hidden columns lie beyond, and a one-line
 * hint above), and keeps "pc-at-start"/"pc-at-end" true as the reader scrolls.  Nothing is
 * fetched and nothing runs without a wide table.
 */
(function () {
  "use strict";
  const SELECTOR = ".bd-article .pst-scrollable-table-container, .bd-article .table-wrapper, "
                 + ".bd-article .cell_output .output.text_html";
  function ends(el) {
    el.classList.toggle("pc-at-start", el.scrollLeft <= 1);
    el.classList.toggle("pc-at-end", el.scrollLeft + el.clientWidth >= el.scrollWidth - 1);
  }
  function mark() {
    for (const el of document.querySelectorAll(SELECTOR)) {
      if (!el.querySelector("table")) continue;
      if (el.parentElement && el.parentElement.closest(".pc-wide")) continue;
      const wide = el.scrollWidth > el.clientWidth + 1;
      el.classList.toggle("pc-wide", wide);
      if (wide) {
        el.setAttribute("tabindex", "0");  // the keyboard scrolls it too
        if (!el.dataset.pcHint) {
          el.dataset.pcHint = "1";
          el.setAttribute("aria-label", "wide table: scroll sideways for more columns");
          el.addEventListener("scroll", () => ends(el), {passive: true});
        }
        ends(el);
      }
    }
  }
  // The scorecard's reference tables (cells tagged sc-table) stack at phone width: each row a
  // block, each cell led by its column's name (CSS in scorecard.css), so no column is squeezed
  // to a letter and no note hides beyond a scroll edge.
  function label() {
    for (const t of document.querySelectorAll(".bd-article .cell.tag_sc-table table")) {
      const heads = Array.from(t.querySelectorAll("thead th")).map((th) => th.innerText.trim());
      for (const tr of t.querySelectorAll("tbody tr")) {
        Array.from(tr.children).forEach((td, i) => {
          if (heads[i] && !td.dataset.label) td.dataset.label = heads[i];
        });
      }
      t.classList.add("pc-stackable");
    }
  }
  function start() { label(); mark(); }
  if (document.readyState === "loading") document.addEventListener("DOMContentLoaded", start);
  else start();
  window.addEventListener("load", mark);
  let timer = null;
  window.addEventListener("resize", () => { clearTimeout(timer); timer = setTimeout(mark, 150); });
})();

"""The bibliography labelled as the text cites: "[Eaton, 1983]" in both (issue 34).

sphinxcontrib-bibtex writes in-text citations author-year (``bibtex_reference_style:
author_year``) but labels the list with pybtex's default alpha labels ("[Eat83]"), so a
reader cannot match one to the other.  This registers a pybtex formatting style whose
labels are the author-year text: the first author's last name, "et al." for three or more,
"and" for two, and the year.
"""

from pybtex.plugin import register_plugin
from pybtex.style.formatting.unsrt import Style as UnsrtStyle
from pybtex.style.labels import BaseLabelStyle


def _names(entry) -> str:
    people = entry.persons.get("author") or entry.persons.get("editor") or []
    # a corporate author is written in braces ({International Civil Aviation Organization}) so
    # that BibTeX keeps it whole; the braces are markup, not part of the name
    last = [" ".join(p.last_names).replace("{", "").replace("}", "") for p in people]
    if not last:
        return entry.fields.get("organization") or entry.fields.get("title", entry.key).split(":")[0]
    if len(last) == 1:
        return last[0]
    if len(last) == 2:
        return f"{last[0]} and {last[1]}"
    return f"{last[0]} et al."


class AuthorYearLabels(BaseLabelStyle):
    """Labels ``Name, Year`` (unique by a, b suffixes where two would be equal)."""

    def format_labels(self, sorted_entries):
        seen: dict[str, int] = {}
        labels = []
        for entry in sorted_entries:
            label = f"{_names(entry)}, {entry.fields.get('year', 'n.d.')}"
            seen[label] = seen.get(label, 0) + 1
            labels.append(label)
        count: dict[str, int] = {}
        for label in labels:
            if seen[label] > 1:
                count[label] = count.get(label, 0) + 1
                yield f"{label}{'abcdefghijklmnopqrstuvwxyz'[count[label] - 1]}"
            else:
                yield label


class AuthorYearStyle(UnsrtStyle):
    """pybtex's unsrt entries, sorted by author and year, labelled author-year."""

    default_label_style = AuthorYearLabels
    default_sorting_style = "author_year_title"


def setup(app):
    register_plugin("pybtex.style.formatting", "author_year_labels", AuthorYearStyle)
    return {"parallel_read_safe": True, "parallel_write_safe": True}

"""Reports: the one published-vs-simulated check (`published`), the HTML/Markdown report of run
folders (`html`) and the application studies (`studies`, a registry)."""

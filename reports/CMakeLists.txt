# reports/: everything that shows a result. draw/ is the drawing kit (MathGL figures, OSMesa renders,
# the HTML + Markdown page builder, progress); pages/ has one report page per job, built with draw/.
forcebot_add_children()

"""Pictures of plans and PIPs (matplotlib, loaded only when a picture is asked for).

``style``        colours, sizes, limits; writing figures
``artist``       one state of an arm drawn into an axes
``plan_figure``  the picture of a plan (panels, or the compact view)
``animation``    GIF animations of plans
``pip_figure``   Hasse diagrams of PIPs, rerooted, with the ideal of a goal
``render``       the entry points :func:`render_plan` and :func:`render_pip`
``schedule_figure``  the Gantt chart of a least-time schedule, :func:`render_schedule`
"""

"""The paper's other views of the arms, off the planning path.

``particles``   the hopping-particle view (sections ``sec:Qparticles``, ``sec:Sparticles``)
``pyramid``     the pyramid view of the quadrant arm
``stategraph``  the explicit state graph (networkx), for small arms
"""

"""Small scenario dicts for the CommonOcean tests."""


def north_run(name, ships, own_domain_m=600.0, destination_y_m=5000.0):
    """A scenario: the own ship (paper-usv) from the origin heading north to a destination due
    north, among ``ships``."""
    return {
        "name": name,
        "own_ship": {
            "vessel": "paper-usv",
            "x_east_m": 0.0,
            "y_north_m": 0.0,
            "heading_deg": 0.0,
            "domain_radius_m": own_domain_m,
        },
        "destination": {
            "x_east_m": 0.0,
            "y_north_m": destination_y_m,
            "arrival_tolerance_m": 300.0,
        },
        "obstacles": [],
        "ships": ships,
    }


def ship(name, x_east_m, y_north_m, course_deg, speed_mps, domain_radius_m=600.0):
    return {
        "name": name,
        "x_east_m": x_east_m,
        "y_north_m": y_north_m,
        "course_deg": course_deg,
        "speed_mps": speed_mps,
        "domain_radius_m": domain_radius_m,
    }

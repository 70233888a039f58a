class LaserScan:
    def __init__(self, **kwargs):
        self.ranges, self.angle_min, self.angle_increment, self.range_min, self.scan_time = [], 0.0, 0.0, 0.0, 0.0
        self.__dict__.update(kwargs)

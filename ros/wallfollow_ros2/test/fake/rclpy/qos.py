class QoSProfile:
    def __init__(self, reliability, depth):
        self.reliability, self.depth = reliability, depth


qos_profile_sensor_data = QoSProfile("best_effort", 5)

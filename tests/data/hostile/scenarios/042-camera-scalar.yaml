camera: kinect

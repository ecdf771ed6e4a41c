# Headless: DNS returns every ready pod's address, so clients balance themselves (gRPC round_robin):
#   quadify convert part.msh -o part.vtk --server dns:///quadify.NAMESPACE.svc.cluster.local:50051
apiVersion: v1
kind: Service
metadata:
  name: quadify
  labels:
    app.kubernetes.io/name: quadify
spec:
  clusterIP: None
  selector:
    app.kubernetes.io/name: quadify
  ports:
    - name: grpc
      port: 50051
      targetPort: grpc
      protocol: TCP
      appProtocol: grpc
